#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <macro/geometry/casting_domain.h>
#include <macro/material/enthalpy_relation.h>
#include <macro/material/solidification_path.h>
#include <macro/thermal/solid_fraction_history.h>
#include <macro/thermal/solver_statistics.h>
#include <macro/thermal/thermal_parameters.h>
#include <macro/thermal/thermal_state.h>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace hottear::macro
{
  /** What the model reports at one probe point. */
  struct ProbeValue
  {
    /** K */
    double temperature    = 0.;
    double solid_fraction = 0.;
    /** -dT/dt, K/s */
    double cooling_rate = 0.;
    /** |grad T|, K/m */
    double thermal_gradient = 0.;
    /** |dT/dt| / |grad T|, m/s: speed of the isotherm through the point */
    double isotherm_velocity = 0.;
  };

  /**
   * Transient heat conduction with latent heat in a casting and its mould
   * (docs/macro.md, eq. 1): rho c dT/dt + rho L d(g_s)/dt = div(k grad T),
   * written in the enthalpy form M de/dt = -A T(e) + b with continuous Q1
   * elements, lumped (nodal) mass and lumped Robin terms, and advanced by
   * SUNDIALS ARKode (DIRK, adaptive steps) through deal.II's wrapper. The
   * unknown is the nodal enthalpy divided by the alloy's rho c (an "enthalpy
   * temperature", K), plus one scalar: the heat that entered the domain
   * since t = 0 (the energy-balance check).
   *
   * Distributed over the ranks of the domain's communicator (p4est).
   *
   * Step by step (how the coupling and the mechanics drive it):
   * construct on a shared CastingDomain, setup() (the state is then the
   * initial state at t = 0), then advance_to(t) per macro step. Every
   * advance_to() starts a fresh ARKode integration at the current time
   * (the step size of the state as first step) and returns exactly at t:
   * the result depends only on the macro-step boundaries, never on how
   * often or whether anyone looks. save_state()/restore_state() keep and
   * reinstate the whole future-determining state in memory (a rejected
   * macro step is redone bit for bit); ThermalState::write/read do the same
   * through a checkpoint file. run() is the loop over advance_to() with
   * boundaries every Time/Macro step, calling the observers at t = 0 and at
   * every output time (a multiple of the macro step) after that step is
   * accepted.
   */
  template <int dim> class ThermalModel
  {
  public:
    /** Called on every rank at t = 0 and at each output step. */
    using Observer = std::function<void(const ThermalModel<dim> &model)>;

    /**
     * The model with the path named by Material/Solidification path (not
     * micro), on its own mesh built from Geometry by setup().
     */
    ThermalModel(const ThermalParameters &parameters, const MPI_Comm communicator);

    /**
     * The model with @p path as the alloy's g_s(T) instead of the one named by
     * Material/Solidification path (which is then only a label): how the
     * micro path, computed by coupling/, comes in. The model owns the path.
     */
    ThermalModel(const ThermalParameters &parameters,
                 const MPI_Comm communicator,
                 std::unique_ptr<SolidificationPath> path);

    /**
     * The model on a mesh shared with other models (the mechanics): same
     * cells, same partition. @p path may be null (then the path named by
     * Material/Solidification path). The Geometry entries of @p parameters
     * are ignored in favour of @p domain's.
     */
    ThermalModel(const ThermalParameters &parameters,
                 std::shared_ptr<const CastingDomain<dim>> domain,
                 std::unique_ptr<SolidificationPath> path = nullptr);

    /**
     * Optional volumetric heat source (W/m^3, evaluated with set_time()),
     * used by the manufactured-solution tests. Set before setup().
     */
    void
    set_heat_source(std::shared_ptr<dealii::Function<dim>> source);

    /**
     * Optional initial temperature field (K), replacing the uniform entries of
     * Initial conditions (manufactured-solution tests). Set before run().
     */
    void
    set_initial_temperature(std::shared_ptr<dealii::Function<dim>> temperature);

    /**
     * Mesh (unless shared), unknowns, matrices, boundary and probe checks
     * (InputError); sets the initial state at t = 0.
     */
    void
    setup();

    void
    add_observer(const Observer &observer);

    /**
     * Integrates from time() to exactly @p end_time with a fresh ARKode
     * start, updating the solidification history after every accepted
     * ARKode step. Collective. Throws SolverError (time, step, counters) if
     * ARKode gives up; the model is then left at the last macro-step
     * boundary (restore a saved state to go on). @p end_time must exceed
     * time().
     */
    void
    advance_to(const double end_time);

    /**
     * From t = 0 to Time/End time: advance_to() every Time/Macro step (one
     * piece if 0), observers at t = 0 and at every output time (inside a macro
     * step from ARKode's dense output, which does not change the
     * integration). Starts from the initial state each time it is called (a
     * second run() repeats the first bit for bit).
     */
    void
    run();

    /**
     * From time() (a macro-step boundary, e.g. after restore_state() from a
     * checkpoint) to Time/End time: advance_to() every macro step, the
     * observers at every output time in it, then @p after_step (optional:
     * checkpoints) after every macro step. run() is reset_to_initial_state(),
     * the observers at t = 0, and this.
     */
    void
    run_from_current_state(const Observer &after_step = Observer());

    /** Time/Macro step, or Time/End time if that is 0 (s). */
    double
    macro_step() const;

    /** Everything the future depends on, at time() (collective-free copy). */
    ThermalState
    save_state() const;

    /** Reinstates @p state (from save_state() or ThermalState::read) and the observables at its time. */
    void
    restore_state(const ThermalState &state);

    /** Back to the initial state at t = 0 (history and counters cleared). */
    void
    reset_to_initial_state();

    /**
     * @name Read-only state at time() (after setup(), advance_to(),
     * restore_state(); inside observers). Vectors are on the DoFHandler's
     * partition with ghost entries.
     */
    ///@{
    double
    time() const
    {
      return state.time;
    }
    const dealii::DoFHandler<dim> &
    get_dof_handler() const
    {
      return dof_handler;
    }
    const dealii::parallel::distributed::Triangulation<dim> &
    get_triangulation() const
    {
      return domain->get_triangulation();
    }
    /** The shared mesh (null before setup() when the model builds its own). */
    std::shared_ptr<const CastingDomain<dim>>
    get_domain() const
    {
      return domain;
    }
    /** Q1 (the temperature's element). */
    const dealii::FE_Q<dim> &
    get_fe() const
    {
      return fe;
    }
    /** Time at the start of the last advance_to() (the previous macro-step boundary), s. */
    double
    previous_time() const
    {
      return previous_boundary_time;
    }
    /** Nodal temperature (K, ghosted) at previous_time(). */
    const dealii::TrilinosWrappers::MPI::Vector &
    previous_temperature() const
    {
      return previous_temperature_ghosted;
    }
    const ThermalParameters &
    get_parameters() const
    {
      return parameters;
    }
    /** Nodal temperature (K), with ghost entries. */
    const dealii::TrilinosWrappers::MPI::Vector &
    temperature() const
    {
      return temperature_ghosted;
    }
    /** Nodal solid fraction g_s(T), with ghost entries (0 in the mould). */
    const dealii::TrilinosWrappers::MPI::Vector &
    solid_fraction() const
    {
      return solid_fraction_ghosted;
    }
    /** Nodal dT/dt (K/s), with ghost entries. */
    const dealii::TrilinosWrappers::MPI::Vector &
    temperature_rate() const
    {
      return temperature_rate_ghosted;
    }
    /**
     * Nodal time (s) at which T first fell to the path's liquidus
     * (@p liquidus) or to its solidus (g_s = 1), interpolated linearly in T
     * within the accepted ARKode step that crossed it; -1 where it has not
     * happened.
     */
    const dealii::TrilinosWrappers::MPI::Vector &
    solidification_time(const bool liquidus) const
    {
      return liquidus ? liquidus_time_ghosted : solidus_time_ghosted;
    }
    /**
     * @name Criteria inside the thermal steps (docs/macro.md, "Criteria
     * within the thermal steps"). Register after setup(), at the initial
     * state (before the first advance_to()); the registrations survive
     * reset_to_initial_state() and travel with save_state()/checkpoints.
     */
    ///@{
    /**
     * Records, per metal node, the first time g_s reaches @p fraction,
     * interpolated within the accepted ARKode step that crossed it (linear
     * in the integrated enthalpy). Returns the nodal crossing times (s, -1 =
     * not yet; ghosted), a reference that stays valid and current.
     */
    const dealii::TrilinosWrappers::MPI::Vector &
    track_solid_fraction(const double fraction);
    /**
     * Records, per metal node, the time (s) spent with g_s in [@p lower,
     * @p upper] since t = 0, summed over the accepted ARKode steps (the
     * enthalpy linear within each). Returns the nodal values (ghosted), a
     * reference that stays valid and current: the difference over a macro
     * step is that step's time in the window (the brittle-range strain).
     */
    const dealii::TrilinosWrappers::MPI::Vector &
    track_solid_fraction_window(const double lower, const double upper);
    ///@}

    /** Total enthalpy of the domain (J; J/m in 2-D). */
    double
    total_enthalpy() const;
    /** Heat that entered the domain through its boundary and sources since t = 0 (J). */
    double
    heat_received() const;
    /** Volume of solid metal, integral of g_s (m^3; m^2 in 2-D). */
    double
    solid_volume() const;
    /**
     * Slab: the front position (m), solid volume over the cross-section; it is
     * the g_s = 0.5 position for a front along x with a symmetric mushy zone.
     */
    double
    front_position() const;
    /** The solidification path g_s(T) in use. */
    const SolidificationPath &
    solidification_path() const
    {
      return *path;
    }
    /** The values at each Output/Probe points entry (same on all ranks; collective). */
    std::vector<ProbeValue>
    probe_values() const;
    /** Counters summed over every advance_to() since t = 0. */
    const SolverStatistics &
    statistics() const
    {
      return state.statistics;
    }
    /** "direct" or "cg-amg": the linear solver in use. */
    const std::string &
    linear_solver_name() const
    {
      return linear_solver_type;
    }
    ///@}

  private:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    void
    make_boundary_conditions();
    void
    assemble_operators();
    void
    locate_probes();
    /** The initial enthalpy (owned entries of @p enthalpy). */
    void
    set_initial_enthalpy(Vector &enthalpy) const;

    /** Nodal T from the state (owned entries of @p state -> @p temperature_out). */
    void
    compute_temperature(const Vector &state, Vector &temperature_out) const;
    void
    assemble_source(const double t);

    /** ARKode callbacks; they return 0, >0 (retry with smaller step) or <0. */
    int
    implicit_function(const double t, const Vector &state, Vector &rate);
    int
    setup_newton_matrix(const Vector &state, const double gamma, const bool jacobian_ok);
    int
    solve_newton_system(const double gamma, const Vector &rhs, Vector &solution);

    /** Crossing times within the accepted step (t_old, t] from the nodal T at both ends. */
    void
    update_history(const double t, const Vector &temperature_now);
    /** T, g_s, dT/dt and their ghosted copies from the current state; throws on NaN. */
    void
    update_observables();
    /** The full ARKode vector (dofs + heat entry) of the current state. */
    void
    pack_state(Vector &y) const;
    void
    notify_observers() const;
    std::string
    failure_report(const std::string &reason,
                   const double t_start,
                   const double t_end,
                   const double t_reached,
                   const std::string &hint) const;
    /**
     * advance_to() with observers at @p output_times inside the macro step
     * (ARKode's dense output; they do not change the integration).
     */
    void
    advance(const double end_time, const std::vector<double> &output_times);
    /** Observers at @p t with the interpolated ARKode vector @p y (inside a macro step). */
    void
    observe_interpolated(const double t, const Vector &y, const SolverStatistics &live);

    ThermalParameters parameters;
    MPI_Comm communicator;

    std::shared_ptr<const CastingDomain<dim>> domain;
    dealii::FE_Q<dim> fe;
    dealii::DoFHandler<dim> dof_handler;
    dealii::IndexSet owned_dofs;
    dealii::IndexSet relevant_dofs;
    /** Owned dofs plus, on the last rank, the heat-received entry n_dofs. */
    dealii::IndexSet owned_state;
    bool owns_heat_entry = false;

    std::unique_ptr<SolidificationPath> path;
    std::shared_ptr<dealii::Function<dim>> heat_source;
    std::shared_ptr<dealii::Function<dim>> initial_temperature;

    /** Reference volumetric heat capacity rho c of the alloy (J/m^3/K). */
    double reference_capacity = 1.;
    /** Capacity of the heat-received entry: reference_capacity * domain volume. */
    double heat_capacity_scale = 1.;

    /** K + lumped Robin (W/K), and the same with fixed-temperature rows/columns removed. */
    dealii::TrilinosWrappers::SparseMatrix conduction;
    dealii::TrilinosWrappers::SparseMatrix conduction_free;
    dealii::TrilinosWrappers::SparseMatrix newton_matrix;
    /** Robin load h T_inf (W), source load (W) and d(heat flow)/dT (W/K). */
    Vector robin_load, source_load, heat_flow_derivative;

    /** Per owned dof (local index): lumped volume, enthalpy relation, fixed temperature. */
    std::vector<double> lumped_volume;
    std::vector<double> metal_volume;
    std::vector<double> robin_diagonal_local;
    std::vector<EnthalpyRelation> enthalpy_relation;
    std::vector<char> is_fixed;
    std::vector<double> fixed_state;
    std::map<dealii::types::boundary_id, double> fixed_temperatures;
    std::vector<dealii::types::boundary_id> heat_transfer_ids;

    /** Newton data: gamma and dT/dy at the last set-up (only the Newton solver touches them). */
    double newton_gamma = 0.;
    std::vector<double> newton_slope;
    std::string linear_solver_type;
    dealii::SolverControl direct_control{ 1, 0. };
    std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> direct_solver;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg;

    /** Work vectors of the right-hand side and of the Newton solver (separate: no sharing). */
    Vector rhs_temperature, rhs_product;
    Vector newton_temperature, newton_product, newton_rhs, newton_solution;

    /** The state at time(). */
    ThermalState state;
    /** Observables at time() and at the previous macro-step boundary. */
    Vector temperature_ghosted, solid_fraction_ghosted, temperature_rate_ghosted;
    Vector liquidus_time_ghosted, solidus_time_ghosted, previous_temperature_ghosted;
    double previous_boundary_time = 0.;
    /** History update: T, y and time at the end of the last accepted ARKode step. */
    Vector history_temperature, history_enthalpy;
    /** Tracked solid fractions and windows: thresholds, and the macro step's values. */
    SolidFractionHistory fraction_history;
    std::vector<Vector> step_fraction_time, step_window_time;
    /** Pieces of each accepted step on which the tracked fractions use the dense output. */
    static constexpr unsigned int dense_pieces = 8;
    /** Ghosted copies at time() (deque: the references handed out stay valid). */
    std::deque<Vector> fraction_time_ghosted, window_time_ghosted;
    /** Starts the tracked fractions and windows at the current state. */
    void
    initialize_fraction_history();
    double history_time = 0.;
    /** The macro-step's liquidus/solidus times (copied into the state when the step succeeds). */
    Vector step_liquidus_time, step_solidus_time;
    SolverStatistics solver_statistics;

    /** Probes: per point, the owning rank's cell and reference point. */
    struct Probe
    {
      bool found_here = false;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      dealii::Point<dim> reference_point;
    };
    std::vector<Probe> probes;

    std::vector<Observer> observers;

    /** First failure seen inside a callback. */
    std::string failure_message;
  };
} // namespace hottear::macro
