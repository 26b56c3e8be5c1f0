#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>

#include <macro/base/exceptions.h>
#include <macro/feeding/darcy_feeding.h>
#include <macro/geometry/casting_geometry.h>

#include <set>

namespace hottear::macro
{
  using namespace dealii;

  template <int dim>
  DarcyFeeding<dim>::DarcyFeeding(const FeedingParameters &parameters,
                                  const parallel::distributed::Triangulation<dim> &triangulation,
                                  const DoFHandler<dim> &scalar_dof_handler)
      : parameters(parameters),
        triangulation(triangulation),
        dof_handler(scalar_dof_handler),
        communicator(triangulation.get_communicator()),
        permeability(std::make_shared<KozenyCarman<dim>>(parameters.permeability_length,
                                                         parameters.kozeny_carman_constant))
  {
  }

  template <int dim>
  void
  DarcyFeeding<dim>::set_permeability(std::shared_ptr<const Permeability<dim>> law)
  {
    permeability = law;
  }

  template <int dim>
  void
  DarcyFeeding<dim>::setup()
  {
    // The coarse mesh is on every rank: the same answer everywhere.
    std::set<types::boundary_id> ids;
    bool found = false;
    for (const auto &cell : triangulation.cell_iterators_on_level(0))
      if (cell->material_id() == material_id::metal)
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
          {
            ids.insert(cell->face(f)->boundary_id());
            if (cell->face(f)->boundary_id() == parameters.feeder_boundary_id)
            {
              for (unsigned int v = 0; v < cell->face(f)->n_vertices(); ++v)
                feeder_top = found ? std::max(feeder_top, cell->face(f)->vertex(v)[1])
                                   : cell->face(f)->vertex(v)[1];
              found = true;
            }
          }
    if (!found)
    {
      std::string present;
      for (const auto id : ids)
        present += (present.empty() ? "" : ", ") + std::to_string(id);
      throw InputError("Feeding/Feeder boundary id = " +
                       std::to_string(parameters.feeder_boundary_id) +
                       ": no face of the metal's boundary has this id (the metal's boundary "
                       "ids are " +
                       (present.empty() ? std::string("none") : present) + ")");
    }
    owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
    for (Vector *v : { &connected_ghosted,
                       &open_node_ghosted,
                       &pressure_ghosted,
                       &drop_ghosted,
                       &margin_ghosted,
                       &state_ghosted,
                       &critical_rate_ghosted })
      v->reinit(owned_dofs, relevant_dofs, communicator);
  }

  template <int dim>
  double
  DarcyFeeding<dim>::metallostatic_pressure(const Point<dim> &point) const
  {
    return parameters.ambient_pressure +
           parameters.liquid_density * parameters.gravity * (feeder_top - point[1]);
  }

  template <int dim>
  void
  DarcyFeeding<dim>::find_connected_nodes(const Vector &solid_fraction)
  {
    const unsigned int n_vertices = GeometryInfo<dim>::vertices_per_cell;
    cell_open.assign(triangulation.n_active_cells(), 0);
    std::vector<types::global_dof_index> dofs(n_vertices);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial() && cell->material_id() == material_id::metal)
      {
        cell->get_dof_indices(dofs);
        double mean = 0.;
        for (const auto i : dofs)
          mean += solid_fraction(i) / n_vertices;
        cell_open[cell->active_cell_index()] = mean < parameters.closed_solid_fraction;
      }

    Vector sum;
    sum.reinit(owned_dofs, relevant_dofs, communicator, true);
    std::vector<char> local(relevant_dofs.n_elements(), 0);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell_open[cell->active_cell_index()])
      {
        cell->get_dof_indices(dofs);
        for (const auto i : dofs)
          sum(i) += 1.;
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == parameters.feeder_boundary_id)
            for (unsigned int v = 0; v < cell->face(f)->n_vertices(); ++v)
              local[relevant_dofs.index_within_set(cell->face(f)->vertex_dof_index(v, 0))] = 1;
      }
    sum.compress(VectorOperation::add);
    open_node_ghosted = sum;

    // Label propagation: local sweeps to a fixed point, then an exchange,
    // until no rank finds a new connected node.
    double n_connected = -1.;
    while (true)
    {
      bool changed = true;
      while (changed)
      {
        changed = false;
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (!cell->is_artificial() && cell_open[cell->active_cell_index()])
          {
            cell->get_dof_indices(dofs);
            bool any = false;
            for (const auto i : dofs)
              any = any || local[relevant_dofs.index_within_set(i)];
            if (any)
              for (const auto i : dofs)
              {
                char &flag = local[relevant_dofs.index_within_set(i)];
                changed    = changed || !flag;
                flag       = 1;
              }
          }
      }
      Vector marks;
      marks.reinit(owned_dofs, relevant_dofs, communicator, true);
      for (unsigned int k = 0; k < local.size(); ++k)
        if (local[k])
          marks(relevant_dofs.nth_index_in_set(k)) += 1.;
      marks.compress(VectorOperation::add);
      double count = 0.;
      for (const auto i : owned_dofs)
        count += marks(i) > 0. ? 1. : 0.;
      count             = Utilities::MPI::sum(count, communicator);
      connected_ghosted = marks;
      for (unsigned int k = 0; k < local.size(); ++k)
        local[k] = connected_ghosted(relevant_dofs.nth_index_in_set(k)) > 0.;
      if (count == n_connected)
        break;
      n_connected = count;
    }
  }

  template <int dim>
  void
  DarcyFeeding<dim>::set_thermal_strain_rate(const ThermalRate &rate)
  {
    thermal_rate = rate;
  }

  template <int dim>
  void
  DarcyFeeding<dim>::solve(const Vector &solid_fraction,
                           const Vector &solid_fraction_rate,
                           const DoFHandler<dim> *velocity_dofs,
                           const Vector *velocity)
  {
    find_connected_nodes(solid_fraction);

    // Unknown: nodes connected to the feeder, except the feeder's own (q = 0).
    AffineConstraints<double> constraints(relevant_dofs);
    for (const auto i : relevant_dofs)
      if (connected_ghosted(i) <= 0.)
        constraints.add_line(i);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial() && cell_open[cell->active_cell_index()])
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == parameters.feeder_boundary_id)
            for (unsigned int v = 0; v < cell->face(f)->n_vertices(); ++v)
            {
              const auto i = cell->face(f)->vertex_dof_index(v, 0);
              if (!constraints.is_constrained(i))
                constraints.add_line(i);
            }
    constraints.close();

    DynamicSparsityPattern pattern(relevant_dofs);
    DoFTools::make_sparsity_pattern(dof_handler, pattern, constraints, false);
    for (const auto i : owned_dofs)
      pattern.add(i, i);
    SparsityTools::distribute_sparsity_pattern(pattern, owned_dofs, communicator, relevant_dofs);
    TrilinosWrappers::SparseMatrix matrix;
    matrix.reinit(owned_dofs, owned_dofs, pattern, communicator);
    Vector rhs_shrinkage(owned_dofs, communicator), rhs_deformation(owned_dofs, communicator),
        lumped(owned_dofs, communicator), mechanical_rate(owned_dofs, communicator);

    const QGauss<dim> quadrature(2);
    FEValues<dim> fe_values(dof_handler.get_fe(),
                            quadrature,
                            update_values | update_gradients | update_quadrature_points |
                                update_JxW_values);
    std::unique_ptr<FEValues<dim>> velocity_values;
    if (velocity_dofs != nullptr && velocity != nullptr)
      velocity_values = std::make_unique<FEValues<dim>>(velocity_dofs->get_fe(0),
                                                        quadrature,
                                                        update_gradients);
    const unsigned int n_q    = quadrature.size();
    const unsigned int n_dofs = dof_handler.get_fe().n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n_dofs, n_dofs);
    dealii::Vector<double> cell_shrinkage(n_dofs), cell_deformation(n_dofs), cell_lumped(n_dofs),
        cell_rate(n_dofs);
    std::vector<types::global_dof_index> dofs(n_dofs);
    std::vector<double> gs(n_q), gs_rate(n_q), divergence(n_q, 0.);
    const FEValuesExtractors::Vector v_extractor(0);
    const double beta = parameters.shrinkage, mu = parameters.liquid_viscosity;
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned() || !cell_open[cell->active_cell_index()])
        continue;
      cell->get_dof_indices(dofs);
      if (connected_ghosted(dofs[0]) <= 0.)
        continue;
      fe_values.reinit(cell);
      fe_values.get_function_values(solid_fraction, gs);
      fe_values.get_function_values(solid_fraction_rate, gs_rate);
      if (velocity_values)
      {
        const typename DoFHandler<dim>::active_cell_iterator vector_cell(
            &triangulation, cell->level(), cell->index(), velocity_dofs);
        velocity_values->reinit(vector_cell);
        (*velocity_values)[v_extractor].get_function_divergences(*velocity, divergence);
      }
      cell_matrix      = 0.;
      cell_shrinkage   = 0.;
      cell_deformation = 0.;
      cell_lumped      = 0.;
      cell_rate        = 0.;
      for (unsigned int q = 0; q < n_q; ++q)
      {
        // Mass of the mush (docs/theory.md, F1): the solid's mechanical
        // volume change, weighted by the density of what moves with the
        // skeleton (1 + beta g_s: solid at rho_s, liquid at rho_l, over
        // rho_l); its thermal contraction changes the density, not the
        // volume to feed.
        const double mechanical =
            divergence[q] - (thermal_rate ? thermal_rate(typename Triangulation<dim>::active_cell_iterator(
                                                &triangulation, cell->level(), cell->index()),
                                            q)
                          : 0.);
        const double deformation = (1. + beta * gs[q]) * mechanical;
        const SymmetricTensor<2, dim> mobility =
            permeability->permeability(fe_values.quadrature_point(q), gs[q]) / mu;
        const double JxW = fe_values.JxW(q);
        for (unsigned int i = 0; i < n_dofs; ++i)
        {
          const double phi_i = fe_values.shape_value(i, q);
          for (unsigned int j = 0; j < n_dofs; ++j)
            cell_matrix(i, j) +=
                fe_values.shape_grad(i, q) * (mobility * fe_values.shape_grad(j, q)) * JxW;
          cell_shrinkage(i) -= beta * gs_rate[q] * phi_i * JxW;
          cell_deformation(i) -= deformation * phi_i * JxW;
          cell_lumped(i) += phi_i * JxW;
          cell_rate(i) += mechanical * phi_i * JxW;
        }
      }
      constraints.distribute_local_to_global(
          cell_matrix, cell_shrinkage, dofs, matrix, rhs_shrinkage);
      constraints.distribute_local_to_global(cell_deformation, dofs, rhs_deformation);
      lumped.add(dofs, cell_lumped);
      mechanical_rate.add(dofs, cell_rate);
    }
    matrix.compress(VectorOperation::add);
    rhs_shrinkage.compress(VectorOperation::add);
    rhs_deformation.compress(VectorOperation::add);
    lumped.compress(VectorOperation::add);
    mechanical_rate.compress(VectorOperation::add);
    // Rows of nodes outside the flow domain: identity (their value is set below).
    for (const auto i : owned_dofs)
      if (constraints.is_constrained(i))
        matrix.set(i, i, 1.);
    matrix.compress(VectorOperation::insert);

    Vector q_shrinkage(owned_dofs, communicator), q_deformation(owned_dofs, communicator);
    try
    {
      SolverControl control(1, 0.);
      TrilinosWrappers::SolverDirect solver(
          control, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Klu"));
      solver.initialize(matrix);
      solver.solve(q_shrinkage, rhs_shrinkage);
      solver.solve(q_deformation, rhs_deformation);
    }
    catch (const std::exception &error)
    {
      throw SolverError(std::string("Darcy feeding: the pressure solve failed (") +
                        error.what() + ")");
    }
    constraints.distribute(q_shrinkage);
    constraints.distribute(q_deformation);

    // Heights of the owned nodes, from the cells that hold them.
    Vector pressure(owned_dofs, communicator), drop(owned_dofs, communicator),
        margin(owned_dofs, communicator), state(owned_dofs, communicator),
        critical(owned_dofs, communicator);
    std::vector<char> done(owned_dofs.n_elements(), 0);
    double n_cut = 0., cut_volume = 0.;
    std::vector<types::global_dof_index> vertex_dofs(GeometryInfo<dim>::vertices_per_cell);
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      const bool cut_cell = cell_open[cell->active_cell_index()] &&
                            connected_ghosted(cell->vertex_dof_index(0, 0)) <= 0.;
      if (cut_cell)
        cut_volume += cell->measure();
      for (const unsigned int v : cell->vertex_indices())
      {
        const auto i = cell->vertex_dof_index(v, 0);
        if (!owned_dofs.is_element(i) || done[owned_dofs.index_within_set(i)])
          continue;
        done[owned_dofs.index_within_set(i)] = 1;
        const double p_m = metallostatic_pressure(cell->vertex(v));
        if (connected_ghosted(i) > 0.)
        {
          const double q = q_shrinkage(i) + q_deformation(i);
          pressure(i)    = p_m + q;
          state(i)       = feeding_state::fed;
          critical(i)    = -1.;
          const double rate = lumped(i) > 0. ? mechanical_rate(i) / lumped(i) : 0.;
          if (q_deformation(i) < 0. && rate > 0.)
            critical(i) =
                rate * (p_m - parameters.cavitation_pressure + q_shrinkage(i)) / -q_deformation(i);
        }
        else if (open_node_ghosted(i) > 0.)
        {
          pressure(i) = parameters.cavitation_pressure;
          state(i)    = feeding_state::cut_off;
          critical(i) = -1.;
          n_cut += 1.;
        }
        else
        {
          pressure(i) = p_m;
          state(i)    = feeding_state::closed;
          critical(i) = -1.;
        }
        drop(i)   = p_m - pressure(i);
        margin(i) = pressure(i) - parameters.cavitation_pressure;
      }
    }
    for (Vector *v : { &pressure, &drop, &margin, &state, &critical })
      v->compress(VectorOperation::insert);
    pressure_ghosted      = pressure;
    drop_ghosted          = drop;
    margin_ghosted        = margin;
    state_ghosted         = state;
    critical_rate_ghosted = critical;
    cut_off_nodes         = static_cast<unsigned int>(Utilities::MPI::sum(n_cut, communicator));
    cut_off_measure       = Utilities::MPI::sum(cut_volume, communicator);
  }

  template class DarcyFeeding<2>;
  template class DarcyFeeding<3>;
} // namespace hottear::macro
