#pragma once

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <macro/feeding/feeding_parameters.h>
#include <macro/feeding/permeability.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hottear::macro
{
  /** Node states of the feeding problem (the "feeding_state" output field). */
  namespace feeding_state
  {
    /** Solid (all cells around it closed) or in the mould: no liquid to move. */
    constexpr double closed = 0.;
    /** In the mush or liquid connected to the feeder: pressure from Darcy. */
    constexpr double fed = 1.;
    /** In liquid or mush cut off from the feeder: set to the cavitation pressure. */
    constexpr double cut_off = 2.;
  } // namespace feeding_state

  /**
   * Darcy flow of the liquid through the mush (docs/theory.md, eq. F1-F4):
   * div((K / mu) grad q) = beta dg_s/dt + (1 + beta g_s) (div v_s - tr eps_th')
   * (the mass balance of the mush, docs/theory.md F1) for q = p - p_m, p_m = p_a +
   * rho_l g (y_top - y) the metallostatic pressure of the feeder whose top
   * (Feeding/Feeder boundary id, at height y_top) is at p_a. Solved with Q1
   * elements on the scalar (thermal) DoFHandler, over the open metal cells
   * (mean g_s below Feeding/Closed solid fraction) connected to the feeder
   * through open cells; zero flux across the solid. Open cells cut off from
   * the feeder are detected (label propagation across ranks); feeding cannot
   * set their pressure, and a closed pocket that keeps shrinking cavitates,
   * so their nodes get p = p_c and are reported.
   *
   * Solves twice with the same matrix, shrinkage only and deformation only:
   * the sum is the pressure, and their ratio gives RDG's critical strain
   * rate. References the triangulation and DoFHandler (must outlive it).
   */
  template <int dim> class DarcyFeeding
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    DarcyFeeding(const FeedingParameters &parameters,
                 const dealii::parallel::distributed::Triangulation<dim> &triangulation,
                 const dealii::DoFHandler<dim> &scalar_dof_handler);

    /** Replaces Kozeny-Carman (the RVEs' permeability); must outlive the model. */
    void
    set_permeability(std::shared_ptr<const Permeability<dim>> permeability);

    /**
     * Trace of the thermal strain rate (1/s) at quadrature point @p q of the
     * 2 x 2 (x 2) Gauss rule of a locally owned metal cell.
     */
    using ThermalRate = std::function<double(
        const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
        const unsigned int q)>;

    /**
     * The thermal strain rate of the coherent mush, subtracted from div v_s
     * in the deformation term (docs/theory.md, F1): thermal contraction
     * changes the phases' density, not the volume the liquid must fill.
     * Without it the term is (1 + beta g_s) div v_s.
     */
    void
    set_thermal_strain_rate(const ThermalRate &rate);

    /** set_thermal_strain_rate() from @p mechanics' last step (must outlive the feeding). */
    template <typename Mechanics>
    void
    set_mechanics(const Mechanics &mechanics)
    {
      set_thermal_strain_rate([&mechanics](const auto &cell, const unsigned int q)
                              { return mechanics.cell_states(cell)[q].thermal_volumetric_rate; });
    }

    /** Checks the feeder boundary id against the metal's boundary (InputError). */
    void
    setup();

    /**
     * The pressure for nodal @p solid_fraction and its rate (1/s), both
     * ghosted on the scalar DoFHandler, and the solid velocity (m/s, ghosted,
     * on @p velocity_dofs) if @p velocity is not null. Throws SolverError
     * with context if the linear solve fails.
     */
    void
    solve(const Vector &solid_fraction,
          const Vector &solid_fraction_rate,
          const dealii::DoFHandler<dim> *velocity_dofs,
          const Vector *velocity);

    /** @name Nodal results (ghosted, Pa unless stated) */
    ///@{
    const Vector &
    pressure() const
    {
      return pressure_ghosted;
    }
    /** p_m - p: the drop from the feeder's metallostatic pressure. */
    const Vector &
    pressure_drop() const
    {
      return drop_ghosted;
    }
    /** p - p_c: negative where the liquid would cavitate. */
    const Vector &
    cavitation_margin() const
    {
      return margin_ghosted;
    }
    /** feeding_state::closed / fed / cut_off. */
    const Vector &
    node_state() const
    {
      return state_ghosted;
    }
    /**
     * RDG's critical mechanical volumetric strain rate div v_s - tr eps_th'
     * (1/s), -1 where deformation does not lower p.
     */
    const Vector &
    critical_strain_rate() const
    {
      return critical_rate_ghosted;
    }
    ///@}
    /** Nodes cut off from the feeder at the last solve, and the metal volume of their cells. */
    unsigned int
    n_cut_off_nodes() const
    {
      return cut_off_nodes;
    }
    double
    cut_off_volume() const
    {
      return cut_off_measure;
    }
    /** Metallostatic pressure p_m at @p point (Pa). */
    double
    metallostatic_pressure(const dealii::Point<dim> &point) const;

  private:
    /** Marks the metal cells open to flow and the nodes connected to the feeder. */
    void
    find_connected_nodes(const Vector &solid_fraction);

    FeedingParameters parameters;
    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::DoFHandler<dim> &dof_handler;
    MPI_Comm communicator;
    std::shared_ptr<const Permeability<dim>> permeability;
    ThermalRate thermal_rate;
    dealii::IndexSet owned_dofs, relevant_dofs;
    double feeder_top = 0.;

    /** Per active cell: open to flow (metal, mean g_s below the closed fraction). */
    std::vector<char> cell_open;
    /** Per relevant dof (IndexSet position): connected to the feeder / node of an open cell. */
    Vector connected_ghosted, open_node_ghosted;

    Vector pressure_ghosted, drop_ghosted, margin_ghosted, state_ghosted, critical_rate_ghosted;
    unsigned int cut_off_nodes = 0;
    double cut_off_measure     = 0.;
  };
} // namespace hottear::macro
