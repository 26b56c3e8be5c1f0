#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>

#include <macro/base/exceptions.h>
#include <macro/geometry/casting_geometry.h>
#include <macro/mechanics/mechanics_constraints.h>
#include <macro/mechanics/mechanics_model.h>

#include <cmath>
#include <sstream>

namespace hottear::macro
{
  using namespace dealii;

  namespace
  {
    /** A dim x dim symmetric tensor as the in-plane (or full) block of a 3-D one. */
    template <int dim>
    SymmetricTensor<2, 3>
    embed(const SymmetricTensor<2, dim> &t)
    {
      SymmetricTensor<2, 3> out;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = i; j < dim; ++j)
          out[i][j] = t[i][j];
      return out;
    }

    /** Largest principal value of the dim x dim block (the tensile part the criteria use). */
    template <int dim>
    double
    largest_principal(const SymmetricTensor<2, 3> &t)
    {
      SymmetricTensor<2, dim> block;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = i; j < dim; ++j)
          block[i][j] = t[i][j];
      return eigenvalues(block)[0];
    }
  } // namespace

  template <int dim>
  MechanicsModel<dim>::MechanicsModel(
      const MechanicsParameters &parameters,
      const parallel::distributed::Triangulation<dim> &triangulation,
      const DoFHandler<dim> &scalar_dof_handler)
      : parameters(parameters),
        triangulation(triangulation),
        scalar_dof_handler(scalar_dof_handler),
        communicator(triangulation.get_communicator()),
        dof_handler(triangulation),
        solid_law(parameters.solid.law),
        liquid_law(parameters.mush.liquid_shear_viscosity, parameters.mush.liquid_bulk_viscosity)
  {
    fe_collection.push_back(FESystem<dim>(FE_Q<dim>(1), dim));
    fe_collection.push_back(FESystem<dim>(FE_Nothing<dim>(), dim));
    boundary_displacement = std::make_shared<Functions::ZeroFunction<dim>>(dim);
  }

  template <int dim>
  void
  MechanicsModel<dim>::set_law_selector(const LawSelector &selector)
  {
    law_selector = selector;
  }

  template <int dim>
  void
  MechanicsModel<dim>::set_boundary_displacement(std::shared_ptr<Function<dim>> displacement)
  {
    boundary_displacement = displacement;
  }

  template <int dim>
  void
  MechanicsModel<dim>::setup(const std::vector<std::vector<double>> &probe_points)
  {
    const auto &c = parameters.constraints;
    if (!c.traction_ids.empty() && c.traction.size() != dim)
      throw InputError("Mechanics/Constraints/Traction has " + std::to_string(c.traction.size()) +
                       " components; a " + std::to_string(dim) + "-D model needs " +
                       std::to_string(dim));
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        cell->set_active_fe_index(cell->material_id() == material_id::metal ? 0 : 1);
    dof_handler.distribute_dofs(fe_collection);
    owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);

    make_constraints(0.);
    check_rigid_body_modes(parameters.constraints, dof_handler, newton_constraints);

    DynamicSparsityPattern pattern(relevant_dofs);
    DoFTools::make_sparsity_pattern(dof_handler, pattern, newton_constraints, false);
    SparsityTools::distribute_sparsity_pattern(pattern, owned_dofs, communicator, relevant_dofs);
    tangent_matrix.reinit(owned_dofs, owned_dofs, pattern, communicator);
    residual.reinit(owned_dofs, communicator);
    newton_update.reinit(owned_dofs, communicator);
    displacement_owned.reinit(owned_dofs, communicator);
    displacement_ghosted.reinit(owned_dofs, relevant_dofs, communicator);
    velocity_ghosted.reinit(owned_dofs, relevant_dofs, communicator);

    n_q_points = QGauss<dim>(2).size();
    states.assign(triangulation.n_active_cells() * n_q_points, MaterialPointState());
    trial_states = states;

    // Residual scale: the nodal force of a unit strain on a cell of mean size.
    double metal_volume = 0., n_metal_cells = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
      {
        metal_volume += cell->measure();
        n_metal_cells += 1.;
      }
    metal_volume  = Utilities::MPI::sum(metal_volume, communicator);
    n_metal_cells = Utilities::MPI::sum(n_metal_cells, communicator);
    const double h = std::pow(metal_volume / std::max(n_metal_cells, 1.), 1. / dim);
    force_scale    = std::min(parameters.solid.law.young_modulus_hot,
                           parameters.solid.law.young_modulus_cold) *
                  std::pow(h, dim - 1);
    locate_probes(probe_points);
  }

  template <int dim>
  void
  MechanicsModel<dim>::make_constraints(const double t)
  {
    boundary_displacement->set_time(t);
    make_mechanics_constraints(parameters.constraints,
                               dof_handler,
                               relevant_dofs,
                               *boundary_displacement,
                               false,
                               constraints);
    make_mechanics_constraints(parameters.constraints,
                               dof_handler,
                               relevant_dofs,
                               *boundary_displacement,
                               true,
                               newton_constraints);
  }

  template <int dim>
  const ConstitutiveLaw &
  MechanicsModel<dim>::law_at(const Point<dim> &point,
                              const double temperature,
                              const double solid_fraction,
                              const bool coherent) const
  {
    if (law_selector)
      if (const ConstitutiveLaw *law = law_selector(point, temperature, solid_fraction, coherent))
        return *law;
    if (coherent)
      return solid_law;
    return liquid_law;
  }

  template <int dim>
  void
  MechanicsModel<dim>::initialize(const double t,
                                  const Vector &temperature,
                                  const Vector &solid_fraction)
  {
    current_time = t;
    displacement_owned = 0.;
    displacement_ghosted = 0.;
    velocity_ghosted     = 0.;
    const QGauss<dim> quadrature(2);
    FEValues<dim> scalar_values(scalar_dof_handler.get_fe(), quadrature, update_values);
    std::vector<double> T(n_q_points), gs(n_q_points);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
      {
        const typename DoFHandler<dim>::active_cell_iterator scalar_cell(
            &triangulation, cell->level(), cell->index(), &scalar_dof_handler);
        scalar_values.reinit(scalar_cell);
        scalar_values.get_function_values(temperature, T);
        scalar_values.get_function_values(solid_fraction, gs);
        for (unsigned int q = 0; q < n_q_points; ++q)
        {
          auto &state          = states[cell->active_cell_index() * n_q_points + q];
          state                = MaterialPointState();
          state.temperature    = T[q];
          state.solid_fraction = gs[q];
          state.coherent       = gs[q] >= parameters.mush.coherency_solid_fraction;
        }
      }
    trial_states = states;
  }

  template <int dim>
  bool
  MechanicsModel<dim>::assemble(const Vector &trial_ghosted,
                                const Vector &temperature,
                                const Vector &solid_fraction,
                                const double time_step,
                                const bool with_matrix)
  {
    const QGauss<dim> quadrature(2);
    const QGauss<dim - 1> face_quadrature(2);
    const auto &fe = fe_collection[0];
    FEValues<dim> fe_values(fe,
                            quadrature,
                            update_values | update_gradients | update_quadrature_points |
                                update_JxW_values);
    FEFaceValues<dim> face_values(fe, face_quadrature, update_values | update_JxW_values);
    FEValues<dim> scalar_values(scalar_dof_handler.get_fe(), quadrature, update_values);
    const FEValuesExtractors::Vector u(0);
    const unsigned int n_dofs = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n_dofs, n_dofs);
    dealii::Vector<double> cell_residual(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    std::vector<SymmetricTensor<2, dim>> grad_new(n_q_points), grad_old(n_q_points);
    std::vector<double> T(n_q_points), gs(n_q_points);
    std::vector<SymmetricTensor<2, 3>> shape_strain(n_dofs);
    Tensor<1, dim> traction;
    for (unsigned int d = 0; d < dim && d < parameters.constraints.traction.size(); ++d)
      traction[d] = parameters.constraints.traction[d];

    if (with_matrix)
      tangent_matrix = 0.;
    residual = 0.;
    bool laws_converged = true;
    const double coherency = parameters.mush.coherency_solid_fraction;
    const auto &range      = parameters.brittle_range;

    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned() || cell->material_id() != material_id::metal)
        continue;
      fe_values.reinit(cell);
      const typename DoFHandler<dim>::active_cell_iterator scalar_cell(
          &triangulation, cell->level(), cell->index(), &scalar_dof_handler);
      scalar_values.reinit(scalar_cell);
      scalar_values.get_function_values(temperature, T);
      scalar_values.get_function_values(solid_fraction, gs);
      fe_values[u].get_function_symmetric_gradients(trial_ghosted, grad_new);
      fe_values[u].get_function_symmetric_gradients(displacement_ghosted, grad_old);
      cell_matrix   = 0.;
      cell_residual = 0.;
      for (unsigned int q = 0; q < n_q_points; ++q)
      {
        const std::size_t index        = cell->active_cell_index() * n_q_points + q;
        const MaterialPointState &old  = states[index];
        MaterialPointState &now        = trial_states[index];
        const bool coherent            = gs[q] >= coherency;
        LawInput input;
        input.strain_increment = embed<dim>(grad_new[q]) - embed<dim>(grad_old[q]);
        input.time_step        = time_step;
        input.temperature      = T[q];
        input.solid_fraction   = gs[q];
        // Thermal strain only from a point that was already coherent: its
        // strain-free reference is the state at coherency (docs/theory.md, M2).
        if (coherent && old.coherent)
          input.thermal_strain_increment =
              parameters.thermal_expansion(0.5 * (T[q] + old.temperature)) *
              (T[q] - old.temperature) * unit_symmetric_tensor<3>();
        MaterialPointState start = old;
        if (coherent && !old.coherent)
          start.stress = SymmetricTensor<2, 3>();
        const ConstitutiveLaw &law = law_at(fe_values.quadrature_point(q), T[q], gs[q], coherent);
        const LawResult result     = law.update(input, start);
        laws_converged             = laws_converged && result.converged;

        now                = old;
        now.stress         = result.stress;
        now.strain         = old.strain + input.strain_increment;
        now.thermal_strain = old.thermal_strain + input.thermal_strain_increment;
        now.viscoplastic_strain += result.viscoplastic_strain_increment;
        now.equivalent_viscoplastic_strain +=
            std::sqrt(2. / 3.) * result.viscoplastic_strain_increment.norm();
        now.strain_rate    = input.strain_increment / time_step;
        now.temperature    = T[q];
        now.solid_fraction = gs[q];
        now.coherent       = coherent;
        if (gs[q] >= range.lower && gs[q] <= range.upper)
          now.brittle_strain += std::max(
              0., largest_principal<dim>(input.strain_increment - input.thermal_strain_increment));

        const double JxW = fe_values.JxW(q);
        for (unsigned int i = 0; i < n_dofs; ++i)
          shape_strain[i] = embed<dim>(fe_values[u].symmetric_gradient(i, q));
        for (unsigned int i = 0; i < n_dofs; ++i)
        {
          cell_residual(i) += (shape_strain[i] * result.stress) * JxW;
          if (with_matrix)
          {
            const SymmetricTensor<2, 3> row = shape_strain[i] * result.tangent;
            for (unsigned int j = 0; j < n_dofs; ++j)
              cell_matrix(i, j) += (row * shape_strain[j]) * JxW;
          }
        }
      }
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          for (const unsigned int id : parameters.constraints.traction_ids)
            if (cell->face(f)->boundary_id() == id)
            {
              face_values.reinit(cell, f);
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                for (unsigned int i = 0; i < n_dofs; ++i)
                  cell_residual(i) -=
                      (face_values[u].value(i, q) * traction) * face_values.JxW(q);
            }
      cell->get_dof_indices(dof_indices);
      if (with_matrix)
        newton_constraints.distribute_local_to_global(
            cell_matrix, cell_residual, dof_indices, tangent_matrix, residual);
      else
        newton_constraints.distribute_local_to_global(cell_residual, dof_indices, residual);
    }
    if (with_matrix)
      tangent_matrix.compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
    return Utilities::MPI::min(laws_converged ? 1 : 0, communicator) == 1;
  }

  template <int dim>
  bool
  MechanicsModel<dim>::step(const double t, const Vector &temperature, const Vector &solid_fraction)
  {
    Timer timer;
    const double time_step = t - current_time;
    std::ostringstream report;
    report << "mechanics step from t = " << current_time << " s to " << t
           << " s (step " << time_step << " s): ";
    failure_message.clear();
    if (!(time_step > 0.))
      throw SolverError(report.str() + "the step is not positive");

    make_constraints(t);
    Vector trial(displacement_owned);
    constraints.distribute(trial);
    Vector trial_ghosted(owned_dofs, relevant_dofs, communicator);
    const double tolerance = parameters.solver.newton_tolerance * force_scale;
    std::vector<double> residual_history;
    bool converged = false;
    for (unsigned int it = 0; it <= parameters.solver.maximum_newton_iterations; ++it)
    {
      trial_ghosted = trial;
      const bool laws_ok =
          assemble(trial_ghosted, temperature, solid_fraction, time_step, true);
      const double norm = residual.l2_norm();
      residual_history.push_back(norm);
      if (!laws_ok || !std::isfinite(norm))
      {
        report << (laws_ok ? "a non-finite residual" : "a constitutive law did not converge")
               << " at Newton iteration " << it;
        break;
      }
      if (norm <= tolerance)
      {
        converged = true;
        solver_statistics.n_newton_iterations += it;
        break;
      }
      if (it == parameters.solver.maximum_newton_iterations)
      {
        report << "Newton did not converge in " << it << " iterations";
        break;
      }
      SolverControl control(1, 0.);
      TrilinosWrappers::SolverDirect solver(control,
                                            TrilinosWrappers::SolverDirect::AdditionalData(
                                                false, "Amesos_Klu"));
      residual *= -1.;
      solver.solve(tangent_matrix, newton_update, residual);
      newton_constraints.distribute(newton_update);
      trial += newton_update;
    }
    solver_statistics.wall_time += timer.wall_time();
    solver_statistics.last_residuals = residual_history;
    if (!converged)
    {
      report << "; residuals";
      for (const double r : residual_history)
        report << ' ' << r;
      report << " (tolerance " << tolerance << ")";
      failure_message = report.str();
      trial_states    = states;
      ++solver_statistics.n_failed_steps;
      return false;
    }
    states = trial_states;
    Vector velocity(trial);
    velocity -= displacement_owned;
    velocity /= time_step;
    velocity_ghosted     = velocity;
    displacement_owned   = trial;
    displacement_ghosted = trial;
    last_step_size       = time_step;
    current_time         = t;
    ++solver_statistics.n_steps;
    return true;
  }

  template <int dim>
  MechanicsState
  MechanicsModel<dim>::save_state() const
  {
    MechanicsState state;
    state.time         = current_time;
    state.last_step    = last_step_size;
    state.states       = states;
    state.displacement = displacement_owned;
    state.velocity.reinit(owned_dofs, communicator);
    state.velocity = velocity_ghosted;
    return state;
  }

  template <int dim>
  void
  MechanicsModel<dim>::restore_state(const MechanicsState &state)
  {
    if (state.states.size() != states.size())
      throw SolverError("MechanicsModel::restore_state: a state of " +
                        std::to_string(state.states.size()) + " quadrature points for a model of " +
                        std::to_string(states.size()));
    current_time         = state.time;
    last_step_size       = state.last_step;
    states               = state.states;
    trial_states         = states;
    displacement_owned   = state.displacement;
    displacement_ghosted = state.displacement;
    velocity_ghosted     = state.velocity;
  }

  template <int dim>
  dealii::Vector<float>
  MechanicsModel<dim>::cell_means(
      const std::function<double(const MaterialPointState &)> &quantity) const
  {
    dealii::Vector<float> means(triangulation.n_active_cells());
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
      {
        double sum = 0.;
        for (unsigned int q = 0; q < n_q_points; ++q)
          sum += quantity(states[cell->active_cell_index() * n_q_points + q]);
        means(cell->active_cell_index()) = sum / n_q_points;
      }
    return means;
  }

  template <int dim>
  std::pair<double, Point<dim>>
  MechanicsModel<dim>::largest_brittle_strain() const
  {
    const QGauss<dim> quadrature(2);
    FEValues<dim> fe_values(fe_collection[0], quadrature, update_quadrature_points);
    double largest = -1.;
    Point<dim> where;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
      {
        fe_values.reinit(cell);
        for (unsigned int q = 0; q < n_q_points; ++q)
        {
          const double value = states[cell->active_cell_index() * n_q_points + q].brittle_strain;
          if (value > largest)
          {
            largest = value;
            where   = fe_values.quadrature_point(q);
          }
        }
      }
    const double global = Utilities::MPI::max(largest, communicator);
    // The lowest rank holding the maximum reports its point.
    const unsigned int rank  = Utilities::MPI::this_mpi_process(communicator);
    const unsigned int owner = Utilities::MPI::min(
        largest == global ? rank : Utilities::MPI::n_mpi_processes(communicator), communicator);
    std::vector<double> coordinates(dim, 0.);
    if (rank == owner)
      for (unsigned int d = 0; d < dim; ++d)
        coordinates[d] = where[d];
    Utilities::MPI::sum(coordinates, communicator, coordinates);
    for (unsigned int d = 0; d < dim; ++d)
      where[d] = coordinates[d];
    return { global, where };
  }

  template <int dim>
  void
  MechanicsModel<dim>::locate_probes(const std::vector<std::vector<double>> &probe_points)
  {
    const unsigned int rank    = Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(communicator);
    const MappingQ1<dim> mapping;
    probes.clear();
    for (const auto &coordinates : probe_points)
    {
      Point<dim> point;
      for (unsigned int d = 0; d < dim && d < coordinates.size(); ++d)
        point[d] = coordinates[d];
      Probe probe;
      try
      {
        const auto found = GridTools::find_active_cell_around_point(mapping, dof_handler, point);
        if (found.first.state() == IteratorState::valid && found.first->is_locally_owned())
        {
          probe.found_here      = true;
          probe.cell            = found.first;
          probe.reference_point = GeometryInfo<dim>::project_to_unit_cell(found.second);
        }
      }
      catch (...)
      {
        // Not in this rank's part of the mesh.
      }
      // One rank per probe: the lowest that found it.
      const unsigned int owner =
          Utilities::MPI::min(probe.found_here ? rank : n_ranks, communicator);
      probe.found_here = probe.found_here && owner == rank;
      probes.push_back(probe);
    }
  }

  template <int dim>
  std::vector<MechanicsProbeValue>
  MechanicsModel<dim>::probe_values() const
  {
    constexpr unsigned int n_fields = 6 + 6 + 1;
    std::vector<double> values(n_fields * probes.size(), 0.);
    const MappingQ1<dim> mapping;
    const FEValuesExtractors::Vector u(0);
    for (unsigned int p = 0; p < probes.size(); ++p)
      if (probes[p].found_here && probes[p].cell->material_id() == material_id::metal)
      {
        const Quadrature<dim> at_point(probes[p].reference_point);
        FEValues<dim> fe_values(mapping, fe_collection[0], at_point, update_gradients);
        fe_values.reinit(probes[p].cell);
        std::vector<SymmetricTensor<2, dim>> rate(1);
        fe_values[u].get_function_symmetric_gradients(velocity_ghosted, rate);
        const auto rate3 = embed<dim>(rate[0]);
        SymmetricTensor<2, 3> stress;
        double brittle = 0.;
        const MaterialPointState *cell_state = cell_states(probes[p].cell);
        for (unsigned int q = 0; q < n_q_points; ++q)
        {
          stress += cell_state[q].stress / n_q_points;
          brittle += cell_state[q].brittle_strain / n_q_points;
        }
        for (unsigned int k = 0; k < 6; ++k)
        {
          const auto ij = SymmetricTensor<2, 3>::unrolled_to_component_indices(k);
          values[n_fields * p + k]     = rate3[ij];
          values[n_fields * p + 6 + k] = stress[ij];
        }
        values[n_fields * p + 12] = brittle;
      }
    Utilities::MPI::sum(values, communicator, values);
    std::vector<MechanicsProbeValue> result(probes.size());
    for (unsigned int p = 0; p < probes.size(); ++p)
    {
      for (unsigned int k = 0; k < 6; ++k)
      {
        const auto ij               = SymmetricTensor<2, 3>::unrolled_to_component_indices(k);
        result[p].strain_rate[ij]   = values[n_fields * p + k];
        result[p].stress[ij]        = values[n_fields * p + 6 + k];
      }
      result[p].brittle_strain = values[n_fields * p + 12];
    }
    return result;
  }

  template class MechanicsModel<2>;
  template class MechanicsModel<3>;
} // namespace hottear::macro
