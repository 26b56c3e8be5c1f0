#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <macro/mechanics/constitutive_law.h>
#include <macro/mechanics/elasto_viscoplastic_law.h>
#include <macro/mechanics/linear_viscous_law.h>
#include <macro/mechanics/mechanics_parameters.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hottear::macro
{
  /** Counters of the mechanics solves (summed over the run). */
  struct MechanicsStatistics
  {
    unsigned int n_steps            = 0;
    unsigned int n_failed_steps     = 0;
    unsigned int n_newton_iterations = 0;
    double wall_time                = 0.;
    /** Residual norms of the Newton iterations of the last step attempted (N/m in 2-D). */
    std::vector<double> last_residuals;
  };

  /**
   * Everything the mechanics' future depends on after an accepted step (a
   * value: copy it to keep a state, give it back to restore_state()). The
   * quadrature-point states and the owned displacement / velocity entries
   * are this rank's part; used to reject an accepted step (the coupling's
   * cuts) and by checkpoints.
   */
  struct MechanicsState
  {
    double time      = 0.;
    double last_step = 0.;
    std::vector<MaterialPointState> states;
    dealii::TrilinosWrappers::MPI::Vector displacement, velocity;
  };

  /** What the mechanics reports at one probe point. */
  struct MechanicsProbeValue
  {
    /** Strain rate sym(grad v) at the point (1/s), 3-D components (zz = 0 in plane strain). */
    dealii::SymmetricTensor<2, 3> strain_rate;
    /** Cell-mean stress (Pa) and brittle-range strain of the cell holding the point. */
    dealii::SymmetricTensor<2, 3> stress;
    double brittle_strain = 0.;
  };

  /**
   * Quasi-static small-strain momentum balance div(sigma) = 0 of the metal
   * (docs/theory.md, "Macro mechanics"; plane strain for dim = 2), on a mesh
   * it shares with the thermal model, driven by the nodal temperature and
   * solid fraction the thermal model computes on its scalar Q1 DoFHandler.
   * Continuous Q1 displacements on the metal (material id 0), FE_Nothing on
   * the mould (the mould is rigid: it holds the metal through Mould contact).
   * Each step solves for the displacement at the step's end by Newton
   * iterations with the laws' consistent tangent; a step that fails leaves
   * the state unchanged (step() returns false) so that the caller can cut it.
   *
   * The law at each quadrature point is chosen by state (coherent:
   * ElastoViscoplasticLaw, else LinearViscousLaw) unless a LawSelector
   * returns another one there: how an RVE's effective viscosity
   * (ViscosityTensorLaw) replaces the mushy-zone law.
   *
   * References the triangulation and the scalar DoFHandler, which must
   * outlive the model.
   */
  template <int dim> class MechanicsModel
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    /**
     * Returns the law for a quadrature point at @p point with temperature
     * @p temperature, solid fraction @p solid_fraction, coherent or not, or
     * nullptr for the built-in choice. The law must outlive the model.
     */
    using LawSelector = std::function<const ConstitutiveLaw *(const dealii::Point<dim> &point,
                                                               const double temperature,
                                                               const double solid_fraction,
                                                               const bool coherent)>;

    MechanicsModel(const MechanicsParameters &parameters,
                   const dealii::parallel::distributed::Triangulation<dim> &triangulation,
                   const dealii::DoFHandler<dim> &scalar_dof_handler);

    void
    set_law_selector(const LawSelector &selector);

    /**
     * Displacement (m) imposed on Fixed boundary ids (zero by default),
     * evaluated at the end of each step with set_time(). Set before setup().
     */
    void
    set_boundary_displacement(std::shared_ptr<dealii::Function<dim>> displacement);

    /** Unknowns, constraints, the rigid-body check (InputError) and probes. */
    void
    setup(const std::vector<std::vector<double>> &probe_points = {});

    /**
     * The state at time @p t: zero displacement and stress, T and g_s (nodal,
     * ghosted, on the scalar DoFHandler) stored at the quadrature points.
     */
    void
    initialize(const double t, const Vector &temperature, const Vector &solid_fraction);

    /**
     * One step to time @p t with the nodal T and g_s at its end. Returns
     * false, state unchanged and failure_report() set, if a law or Newton
     * failed to converge or a non-finite value appeared.
     */
    bool
    step(const double t, const Vector &temperature, const Vector &solid_fraction);

    /** The state after the last accepted step (collective-free copy). */
    MechanicsState
    save_state() const;

    /** Reinstates a state from save_state() on the same mesh and ranks. */
    void
    restore_state(const MechanicsState &state);

    /** Why the last step() failed: time, step size, iterations, residuals. */
    const std::string &
    failure_report() const
    {
      return failure_message;
    }

    /** @name State after the last accepted step */
    ///@{
    double
    time() const
    {
      return current_time;
    }
    double
    last_step() const
    {
      return last_step_size;
    }
    const dealii::DoFHandler<dim> &
    get_dof_handler() const
    {
      return dof_handler;
    }
    /** Nodal displacement (m) and velocity over the last step (m/s), with ghosts. */
    const Vector &
    displacement() const
    {
      return displacement_ghosted;
    }
    const Vector &
    velocity() const
    {
      return velocity_ghosted;
    }
    /** Quadrature-point states of a locally owned metal cell. */
    const MaterialPointState *
    cell_states(const typename dealii::Triangulation<dim>::active_cell_iterator &cell) const
    {
      return states.data() + cell->active_cell_index() * n_q_points;
    }
    unsigned int
    n_quadrature_points() const
    {
      return n_q_points;
    }
    /**
     * Mean of @p quantity over the quadrature points of each locally owned
     * metal cell (0 elsewhere), indexed by active cell index: output fields.
     */
    dealii::Vector<float>
    cell_means(const std::function<double(const MaterialPointState &)> &quantity) const;
    /** Values at the probe points given to setup() (same on all ranks; collective). */
    std::vector<MechanicsProbeValue>
    probe_values() const;
    /**
     * The largest brittle-range strain over the metal and the location of its
     * quadrature point (collective).
     */
    std::pair<double, dealii::Point<dim>>
    largest_brittle_strain() const;
    const MechanicsStatistics &
    statistics() const
    {
      return solver_statistics;
    }
    const MechanicsParameters &
    get_parameters() const
    {
      return parameters;
    }
    ///@}

  private:
    /** Assembles tangent and residual at @p trial, filling trial_states; false if a law failed. */
    bool
    assemble(const Vector &trial_ghosted,
             const Vector &temperature,
             const Vector &solid_fraction,
             const double time_step,
             const bool with_matrix);
    void
    make_constraints(const double t);
    /** The law at one point: the selector's, else the built-in one by state. */
    const ConstitutiveLaw &
    law_at(const dealii::Point<dim> &point,
           const double temperature,
           const double solid_fraction,
           const bool coherent) const;
    void
    locate_probes(const std::vector<std::vector<double>> &probe_points);

    MechanicsParameters parameters;
    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::DoFHandler<dim> &scalar_dof_handler;
    MPI_Comm communicator;

    dealii::hp::FECollection<dim> fe_collection;
    dealii::DoFHandler<dim> dof_handler;
    dealii::IndexSet owned_dofs, relevant_dofs;
    dealii::AffineConstraints<double> constraints, newton_constraints;
    std::shared_ptr<dealii::Function<dim>> boundary_displacement;
    dealii::TrilinosWrappers::SparseMatrix tangent_matrix;
    Vector residual, newton_update;
    Vector displacement_owned, displacement_ghosted, velocity_ghosted;

    ElastoViscoplasticLaw solid_law;
    LinearViscousLaw liquid_law;
    LawSelector law_selector;

    unsigned int n_q_points = 0;
    std::vector<MaterialPointState> states, trial_states;
    /** Residual scale E_hot h^(dim-1) (N/m in 2-D). */
    double force_scale = 1.;

    double current_time   = 0.;
    double last_step_size = 0.;
    std::string failure_message;
    MechanicsStatistics solver_statistics;

    struct Probe
    {
      bool found_here = false;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      dealii::Point<dim> reference_point;
    };
    std::vector<Probe> probes;
  };
} // namespace hottear::macro
