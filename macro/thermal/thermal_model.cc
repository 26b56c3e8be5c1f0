#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <macro/base/exceptions.h>
#include <macro/geometry/casting_geometry.h>
#include <macro/thermal/arkode_stepper.h>
#include <macro/thermal/thermal_model.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace hottear::macro
{
  using namespace dealii;

  namespace
  {
    double
    wall_clock()
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    }

    std::string
    list_ids(const std::set<types::boundary_id> &ids)
    {
      std::string out;
      for (const auto id : ids)
        out += (out.empty() ? "" : ", ") + std::to_string(id);
      return out;
    }

    /** The path named by the scene, after the entry checks (their messages come first). */
    std::unique_ptr<SolidificationPath>
    make_named_path(const ThermalParameters &parameters)
    {
      parameters.check();
      const auto &m = parameters.material;
      return make_solidification_path(m.solidification_path,
                                      m.liquidus_temperature,
                                      m.solidus_temperature,
                                      m.melting_temperature,
                                      m.partition_coefficient,
                                      m.eutectic_interval);
    }
  } // namespace

  template <int dim>
  ThermalModel<dim>::ThermalModel(const ThermalParameters &parameters, const MPI_Comm communicator)
      : ThermalModel(parameters, communicator, make_named_path(parameters))
  {
  }

  template <int dim>
  ThermalModel<dim>::ThermalModel(const ThermalParameters &parameters,
                                  const MPI_Comm communicator,
                                  std::unique_ptr<SolidificationPath> path)
      : parameters(parameters), communicator(communicator), fe(1), path(std::move(path))
  {
    parameters.check();
    if (this->path == nullptr)
      throw InputError("ThermalModel: no solidification path given");
    reference_capacity = parameters.material.density * parameters.material.specific_heat;
  }

  template <int dim>
  ThermalModel<dim>::ThermalModel(const ThermalParameters &parameters,
                                  std::shared_ptr<const CastingDomain<dim>> shared_domain,
                                  std::unique_ptr<SolidificationPath> given_path)
      : ThermalModel(parameters,
                     shared_domain->get_communicator(),
                     given_path ? std::move(given_path) : make_named_path(parameters))
  {
    domain = shared_domain;
  }

  template <int dim>
  void
  ThermalModel<dim>::set_heat_source(std::shared_ptr<Function<dim>> source)
  {
    heat_source = source;
  }

  template <int dim>
  void
  ThermalModel<dim>::set_initial_temperature(std::shared_ptr<Function<dim>> temperature)
  {
    initial_temperature = temperature;
  }

  template <int dim>
  void
  ThermalModel<dim>::add_observer(const Observer &observer)
  {
    observers.push_back(observer);
  }

  template <int dim>
  void
  ThermalModel<dim>::setup()
  {
    if (!domain)
      domain = std::make_shared<const CastingDomain<dim>>(parameters.geometry, communicator);
    dof_handler.reinit(domain->get_triangulation());
    dof_handler.distribute_dofs(fe);
    owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
    AssertThrow(owned_dofs.is_contiguous(), ExcInternalError());

    const types::global_dof_index n_dofs = dof_handler.n_dofs();
    owns_heat_entry                      = Utilities::MPI::this_mpi_process(communicator) ==
                      Utilities::MPI::n_mpi_processes(communicator) - 1;
    owned_state = IndexSet(n_dofs + 1);
    owned_state.add_indices(owned_dofs);
    if (owns_heat_entry)
      owned_state.add_index(n_dofs);
    owned_state.compress();

    const std::string &solver = parameters.linear_solver.type;
    linear_solver_type =
        (solver == "auto")
            ? (n_dofs < parameters.linear_solver.auto_threshold ? "direct" : "cg-amg")
            : solver;

    make_boundary_conditions();
    assemble_operators();
    locate_probes();

    for (Vector *v : { &rhs_temperature,
                       &rhs_product,
                       &newton_temperature,
                       &newton_product,
                       &newton_rhs,
                       &newton_solution,
                       &history_temperature,
                       &history_enthalpy,
                       &step_liquidus_time,
                       &step_solidus_time })
      v->reinit(owned_dofs, communicator);
    for (Vector *v : { &temperature_ghosted,
                       &solid_fraction_ghosted,
                       &temperature_rate_ghosted,
                       &liquidus_time_ghosted,
                       &solidus_time_ghosted,
                       &previous_temperature_ghosted })
      v->reinit(owned_dofs, relevant_dofs, communicator);
    newton_slope.assign(lumped_volume.size(), 1.);
    reset_to_initial_state();
  }

  template <int dim>
  void
  ThermalModel<dim>::make_boundary_conditions()
  {
    const auto &bc = parameters.boundary;
    fixed_temperatures.clear();
    heat_transfer_ids = { bc.heat_transfer_ids.begin(), bc.heat_transfer_ids.end() };
    if (parameters.geometry.type == "slab")
    {
      if (bc.left_type == "temperature")
        fixed_temperatures[0] = bc.left_temperature;
      else if (bc.left_type == "heat transfer")
        heat_transfer_ids.push_back(0);
    }
    for (const unsigned int id : bc.fixed_temperature_ids)
      fixed_temperatures[id] = bc.fixed_temperature;

    const std::set<types::boundary_id> &mesh_ids = domain->boundary_ids();
    const std::string &mesh_name                 = domain->description();
    const auto check = [&](const std::string &entry, const unsigned int id)
    {
      if (mesh_ids.count(id) == 0)
        throw InputError("Boundary conditions/" + entry + " contains " + std::to_string(id) + ": " +
                         mesh_name + " has no boundary with id " + std::to_string(id) +
                         " (its boundary ids are " + list_ids(mesh_ids) + ")");
    };
    for (const unsigned int id : bc.fixed_temperature_ids)
      check("Fixed temperature boundary ids", id);
    for (const unsigned int id : bc.heat_transfer_ids)
      check("Heat transfer boundary ids", id);
  }

  template <int dim>
  void
  ThermalModel<dim>::assemble_operators()
  {
    const auto &metal = parameters.material;
    const auto &mould = parameters.mould;

    AffineConstraints<double> fixed_constraints(relevant_dofs);
    std::map<types::global_dof_index, double> fixed_value;
    for (const auto &[id, value] : fixed_temperatures)
    {
      const IndexSet dofs = DoFTools::extract_boundary_dofs(dof_handler, ComponentMask(), { id });
      for (const auto i : dofs)
      {
        fixed_value[i] = value;
        if (!fixed_constraints.is_constrained(i))
          fixed_constraints.add_line(i);
      }
    }
    fixed_constraints.close();

    DynamicSparsityPattern pattern(relevant_dofs);
    DoFTools::make_sparsity_pattern(dof_handler, pattern);
    SparsityTools::distribute_sparsity_pattern(pattern, owned_dofs, communicator, relevant_dofs);
    conduction.reinit(owned_dofs, owned_dofs, pattern, communicator);
    conduction_free.reinit(owned_dofs, owned_dofs, pattern, communicator);
    newton_matrix.reinit(owned_dofs, owned_dofs, pattern, communicator);

    // Nodal (lumped) quantities, summed over the cells that share the node.
    Vector volume;
    volume.reinit(owned_dofs, relevant_dofs, communicator, true);
    Vector metal_vol;
    metal_vol.reinit(owned_dofs, relevant_dofs, communicator, true);
    Vector capacity;
    capacity.reinit(owned_dofs, relevant_dofs, communicator, true);
    Vector latent;
    latent.reinit(owned_dofs, relevant_dofs, communicator, true);
    Vector robin_diagonal;
    robin_diagonal.reinit(owned_dofs, relevant_dofs, communicator, true);
    Vector robin;
    robin.reinit(owned_dofs, relevant_dofs, communicator, true);

    const QGauss<dim> quadrature(2);
    const QGaussLobatto<dim> nodal_quadrature(2);
    const QGaussLobatto<dim - 1> nodal_face_quadrature(2);
    FEValues<dim> fe_values(fe, quadrature, update_gradients | update_JxW_values);
    FEValues<dim> nodal_values(fe, nodal_quadrature, update_values | update_JxW_values);
    FEFaceValues<dim> face_values(fe, nodal_face_quadrature, update_values | update_JxW_values);

    const unsigned int n = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    dealii::Vector<double> cell_volume(n), cell_robin(n);
    std::vector<types::global_dof_index> dofs(n);
    const double h     = parameters.boundary.heat_transfer_coefficient;
    const double t_inf = parameters.boundary.ambient_temperature;

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        const bool is_metal = cell->material_id() == material_id::metal;
        const double k      = is_metal ? metal.thermal_conductivity : mould.thermal_conductivity;
        const double rho_c =
            is_metal ? metal.density * metal.specific_heat : mould.density * mould.specific_heat;
        fe_values.reinit(cell);
        nodal_values.reinit(cell);
        cell->get_dof_indices(dofs);
        cell_matrix = 0.;
        cell_volume = 0.;
        cell_robin  = 0.;
        for (const unsigned int q : fe_values.quadrature_point_indices())
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              cell_matrix(i, j) +=
                  k * fe_values.shape_grad(i, q) * fe_values.shape_grad(j, q) * fe_values.JxW(q);
        for (const unsigned int q : nodal_values.quadrature_point_indices())
          for (unsigned int i = 0; i < n; ++i)
            cell_volume(i) += nodal_values.shape_value(i, q) * nodal_values.JxW(q);
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              std::find(heat_transfer_ids.begin(),
                        heat_transfer_ids.end(),
                        cell->face(f)->boundary_id()) != heat_transfer_ids.end())
          {
            face_values.reinit(cell, f);
            for (const unsigned int q : face_values.quadrature_point_indices())
              for (unsigned int i = 0; i < n; ++i)
                cell_robin(i) += h * face_values.shape_value(i, q) * face_values.JxW(q);
          }
        for (unsigned int i = 0; i < n; ++i)
          cell_matrix(i, i) += cell_robin(i);

        conduction.add(dofs, cell_matrix);
        fixed_constraints.distribute_local_to_global(cell_matrix, dofs, conduction_free);
        volume.add(dofs, cell_volume);
        robin_diagonal.add(dofs, cell_robin);
        dealii::Vector<double> scaled(cell_volume);
        if (is_metal)
          metal_vol.add(dofs, scaled);
        scaled *= rho_c;
        capacity.add(dofs, scaled);
        if (is_metal)
        {
          scaled = cell_volume;
          scaled *= metal.density * metal.latent_heat;
          latent.add(dofs, scaled);
        }
        scaled = cell_robin;
        scaled *= t_inf;
        robin.add(dofs, scaled);
      }
    conduction.compress(VectorOperation::add);
    conduction_free.compress(VectorOperation::add);
    for (Vector *v : { &volume, &metal_vol, &capacity, &latent, &robin_diagonal, &robin })
      v->compress(VectorOperation::add);

    const unsigned int n_owned = owned_dofs.n_elements();
    lumped_volume.resize(n_owned);
    metal_volume.resize(n_owned);
    enthalpy_relation.resize(n_owned);
    is_fixed.assign(n_owned, 0);
    fixed_state.assign(n_owned, 0.);
    robin_diagonal_local.resize(n_owned);
    robin_load.reinit(owned_dofs, communicator);
    source_load.reinit(owned_dofs, communicator);
    heat_flow_derivative.reinit(owned_dofs, communicator);
    Vector fixed_indicator(owned_dofs, communicator);
    double total_volume = 0.;
    for (unsigned int k = 0; k < n_owned; ++k)
    {
      const auto i     = owned_dofs.nth_index_in_set(k);
      lumped_volume[k] = volume(i);
      metal_volume[k]  = metal_vol(i);
      total_volume += volume(i);
      enthalpy_relation[k] =
          EnthalpyRelation(capacity(i) / volume(i), latent(i) / volume(i), path.get());
      robin_diagonal_local[k] = robin_diagonal(i);
      robin_load(i)           = robin(i);
      const auto fixed        = fixed_value.find(i);
      if (fixed != fixed_value.end())
      {
        is_fixed[k]        = 1;
        fixed_state[k]     = enthalpy_relation[k].enthalpy(fixed->second) / reference_capacity;
        fixed_indicator(i) = 1.;
      }
    }
    robin_load.compress(VectorOperation::insert);
    fixed_indicator.compress(VectorOperation::insert);
    heat_capacity_scale = reference_capacity * Utilities::MPI::sum(total_volume, communicator);

    // d(heat flow into the domain)/dT_i = (A 1_fixed)_i - r_i: reactions at
    // fixed-temperature nodes plus the Robin loss (docs/macro.md, eq. 12).
    conduction.vmult(heat_flow_derivative, fixed_indicator);
    for (unsigned int k = 0; k < n_owned; ++k)
      heat_flow_derivative(owned_dofs.nth_index_in_set(k)) -= robin_diagonal_local[k];
    heat_flow_derivative.compress(VectorOperation::insert);
  }

  template <int dim>
  void
  ThermalModel<dim>::locate_probes()
  {
    const unsigned int rank    = Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(communicator);
    const MappingQ1<dim> mapping;
    probes.clear();
    for (const auto &coordinates : parameters.output.probe_points)
    {
      Point<dim> point;
      for (unsigned int d = 0; d < dim; ++d)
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
      const unsigned int owner =
          Utilities::MPI::min(probe.found_here ? rank : n_ranks, communicator);
      if (owner == n_ranks)
      {
        std::ostringstream message;
        message << "Output/Probe points: the point (" << point << ") is outside the domain of the "
                << parameters.geometry.type << " mesh; give points inside the mesh (m)";
        throw InputError(message.str());
      }
      probe.found_here = probe.found_here && owner == rank;
      probes.push_back(probe);
    }
  }

  template <int dim>
  void
  ThermalModel<dim>::compute_temperature(const Vector &state, Vector &temperature_out) const
  {
    const auto *y        = state.begin();
    auto *t              = temperature_out.begin();
    const unsigned int n = lumped_volume.size();
    for (unsigned int k = 0; k < n; ++k)
      t[k] = enthalpy_relation[k].temperature(y[k] * reference_capacity);
  }

  template <int dim>
  void
  ThermalModel<dim>::assemble_source(const double t)
  {
    source_load = 0.;
    if (!heat_source)
      return;
    heat_source->set_time(t);
    Vector load;
    load.reinit(owned_dofs, relevant_dofs, communicator, true);
    const QGaussLobatto<dim> nodal_quadrature(2);
    FEValues<dim> nodal_values(
        fe, nodal_quadrature, update_values | update_JxW_values | update_quadrature_points);
    const unsigned int n = fe.n_dofs_per_cell();
    dealii::Vector<double> cell_load(n);
    std::vector<types::global_dof_index> dofs(n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        nodal_values.reinit(cell);
        cell->get_dof_indices(dofs);
        cell_load = 0.;
        for (const unsigned int q : nodal_values.quadrature_point_indices())
        {
          const double value = heat_source->value(nodal_values.quadrature_point(q));
          for (unsigned int i = 0; i < n; ++i)
            cell_load(i) += value * nodal_values.shape_value(i, q) * nodal_values.JxW(q);
        }
        load.add(dofs, cell_load);
      }
    load.compress(VectorOperation::add);
    source_load = load;
  }

  template <int dim>
  int
  ThermalModel<dim>::implicit_function(const double t, const Vector &state, Vector &rate)
  {
    try
    {
      compute_temperature(state, rhs_temperature);
      const unsigned int n = lumped_volume.size();
      bool finite          = true;
      for (unsigned int k = 0; k < n; ++k)
        finite = finite && std::isfinite(rhs_temperature.begin()[k]);
      if (Utilities::MPI::min(finite ? 1 : 0, communicator) == 0)
      {
        ++solver_statistics.n_recoverable_failures;
        return 1;
      }
      conduction.vmult(rhs_product, rhs_temperature);
      if (heat_source)
        assemble_source(t);

      const double *temperature = rhs_temperature.begin();
      const double *product     = rhs_product.begin();
      const double *robin       = robin_load.begin();
      const double *source      = source_load.begin();
      double *f                 = rate.begin();
      // Heat flow into the domain, from the boundary terms only (eq. 12):
      // Robin exchange, sources, and the reactions of the fixed-T nodes.
      double heat_flow = 0.;
      for (unsigned int k = 0; k < n; ++k)
      {
        heat_flow += robin[k] - robin_diagonal_local[k] * temperature[k] + source[k];
        if (is_fixed[k])
        {
          heat_flow += product[k] - robin[k] - source[k];
          f[k] = 0.;
        }
        else
          f[k] = (robin[k] + source[k] - product[k]) / (reference_capacity * lumped_volume[k]);
      }
      heat_flow = Utilities::MPI::sum(heat_flow, communicator);
      if (owns_heat_entry)
        f[n] = heat_flow / heat_capacity_scale;
      return 0;
    }
    catch (const std::exception &error)
    {
      if (failure_message.empty())
        failure_message = std::string("error in the right-hand side: ") + error.what();
      return -1;
    }
  }

  template <int dim>
  int
  ThermalModel<dim>::setup_newton_matrix(const Vector &state,
                                         const double gamma,
                                         const bool /*jacobian_ok*/)
  {
    try
    {
      compute_temperature(state, newton_temperature);
      const unsigned int n = lumped_volume.size();
      newton_gamma         = gamma;
      newton_matrix.copy_from(conduction_free);
      for (unsigned int k = 0; k < n; ++k)
      {
        const double t  = newton_temperature.begin()[k];
        newton_slope[k] = reference_capacity / enthalpy_relation[k].apparent_capacity(t);
        if (!is_fixed[k])
        {
          const auto i = owned_dofs.nth_index_in_set(k);
          newton_matrix.add(
              i, i, reference_capacity * lumped_volume[k] / (gamma * newton_slope[k]));
        }
      }
      newton_matrix.compress(VectorOperation::add);
      if (linear_solver_type == "direct")
      {
        direct_solver = std::make_unique<TrilinosWrappers::SolverDirect>(
            direct_control, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Klu"));
        direct_solver->initialize(newton_matrix);
      }
      else
      {
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = true;
        data.higher_order_elements = false;
        data.smoother_sweeps       = 2;
        data.aggregation_threshold = 0.02;
        amg                        = std::make_unique<TrilinosWrappers::PreconditionAMG>();
        amg->initialize(newton_matrix, data);
      }
      ++solver_statistics.n_jacobian_setups;
      return 0;
    }
    catch (const std::exception &error)
    {
      if (failure_message.empty())
        failure_message = std::string("error setting up the Newton matrix: ") + error.what();
      return -1;
    }
  }

  template <int dim>
  int
  ThermalModel<dim>::solve_newton_system(const double /*gamma*/, const Vector &rhs, Vector &solution)
  {
    // (I - gamma J) x = rhs with J = -(C M)^{-1} A D; with z = D x this is
    // the SPD system (A + C M / (gamma D)) z = C M rhs / gamma (eq. 14).
    try
    {
      const unsigned int n = lumped_volume.size();
      const double *r      = rhs.begin();
      double *x            = solution.begin();
      const double gamma   = newton_gamma;
      double *z_fixed      = newton_solution.begin();
      for (unsigned int k = 0; k < n; ++k)
        z_fixed[k] = is_fixed[k] ? newton_slope[k] * r[k] : 0.;
      conduction.vmult(newton_product, newton_solution);
      double *b = newton_rhs.begin();
      for (unsigned int k = 0; k < n; ++k)
        b[k] = is_fixed[k]
                   ? 0.
                   : reference_capacity * lumped_volume[k] * r[k] / gamma - newton_product.begin()[k];
      newton_solution = 0.;
      if (linear_solver_type == "direct")
        direct_solver->solve(newton_solution, newton_rhs);
      else
      {
        SolverControl control(1000, parameters.linear_solver.reduction * newton_rhs.l2_norm());
        SolverCG<Vector> cg(control);
        try
        {
          cg.solve(newton_matrix, newton_solution, newton_rhs, *amg);
        }
        catch (const SolverControl::NoConvergence &)
        {
          solver_statistics.n_linear_iterations += control.last_step();
          ++solver_statistics.n_recoverable_failures;
          return 1;
        }
        solver_statistics.n_linear_iterations += control.last_step();
      }
      ++solver_statistics.n_linear_solves;

      double *z = newton_solution.begin();
      for (unsigned int k = 0; k < n; ++k)
        if (is_fixed[k])
        {
          x[k] = r[k];
          z[k] = newton_slope[k] * r[k];
        }
        else
          x[k] = z[k] / newton_slope[k];
      const double heat_flow_change = heat_flow_derivative * newton_solution;
      if (owns_heat_entry)
        x[n] = r[n] + gamma * heat_flow_change / heat_capacity_scale;
      return 0;
    }
    catch (const std::exception &error)
    {
      if (failure_message.empty())
        failure_message = std::string("error in the Newton solve: ") + error.what();
      return -1;
    }
  }

  template <int dim>
  void
  ThermalModel<dim>::set_initial_enthalpy(Vector &state) const
  {
    const auto &initial  = parameters.initial;
    const unsigned int n = lumped_volume.size();
    double *y            = state.begin();
    for (unsigned int k = 0; k < n; ++k)
    {
      if (is_fixed[k])
      {
        y[k] = fixed_state[k];
        continue;
      }
      // A node shared by metal and mould starts with the volume-weighted
      // enthalpy of both initial states (energy-consistent).
      const double metal_share = metal_volume[k] / lumped_volume[k];
      const auto &m            = parameters.material;
      const auto &mo           = parameters.mould;
      const double metal_enthalpy =
          m.density * m.specific_heat * initial.temperature +
          m.density * m.latent_heat * (1. - path->solid_fraction(initial.temperature));
      const double mould_enthalpy = mo.density * mo.specific_heat * initial.mould_temperature;
      y[k] =
          (metal_share * metal_enthalpy + (1. - metal_share) * mould_enthalpy) / reference_capacity;
    }
    if (initial_temperature)
    {
      const MappingQ1<dim> mapping;
      std::map<types::global_dof_index, Point<dim>> support_points;
      DoFTools::map_dofs_to_support_points(mapping, dof_handler, support_points);
      for (unsigned int k = 0; k < n; ++k)
        if (!is_fixed[k])
        {
          const auto i = owned_dofs.nth_index_in_set(k);
          y[k] = enthalpy_relation[k].enthalpy(initial_temperature->value(support_points[i])) /
                 reference_capacity;
        }
    }
  }

  template <int dim>
  void
  ThermalModel<dim>::reset_to_initial_state()
  {
    state      = ThermalState();
    state.time = 0.;
    state.next_step = parameters.time.initial_step;
    state.enthalpy.reinit(owned_dofs, communicator);
    set_initial_enthalpy(state.enthalpy);
    state.heat_received = 0.;
    state.liquidus_time.reinit(owned_dofs, communicator);
    state.solidus_time.reinit(owned_dofs, communicator);
    state.liquidus_time = -1.;
    state.solidus_time  = -1.;
    // Metal that starts at or below a threshold crossed it at t = 0.
    compute_temperature(state.enthalpy, history_temperature);
    const unsigned int n = lumped_volume.size();
    for (unsigned int k = 0; k < n; ++k)
      if (metal_volume[k] > 0.)
      {
        if (history_temperature.begin()[k] <= path->liquidus())
          state.liquidus_time.begin()[k] = 0.;
        if (history_temperature.begin()[k] <= path->solidus())
          state.solidus_time.begin()[k] = 0.;
      }
    initialize_fraction_history();
    update_observables();
    previous_boundary_time       = 0.;
    previous_temperature_ghosted = temperature_ghosted;
  }

  template <int dim>
  void
  ThermalModel<dim>::initialize_fraction_history()
  {
    fraction_history.initialize(
        state.time, state.enthalpy.begin(), state.enthalpy, state.fraction_time, state.window_time);
  }

  template <int dim>
  const TrilinosWrappers::MPI::Vector &
  ThermalModel<dim>::track_solid_fraction(const double fraction)
  {
    if (state.time != 0. || state.statistics.n_steps != 0)
      throw SolverError("track_solid_fraction: register before the first advance_to()");
    fraction_history.add_fraction(
        fraction, *path, enthalpy_relation, metal_volume, reference_capacity);
    initialize_fraction_history();
    fraction_time_ghosted.emplace_back(owned_dofs, relevant_dofs, communicator);
    update_observables();
    return fraction_time_ghosted.back();
  }

  template <int dim>
  const TrilinosWrappers::MPI::Vector &
  ThermalModel<dim>::track_solid_fraction_window(const double lower, const double upper)
  {
    if (state.time != 0. || state.statistics.n_steps != 0)
      throw SolverError("track_solid_fraction_window: register before the first advance_to()");
    fraction_history.add_window(
        lower, upper, *path, enthalpy_relation, metal_volume, reference_capacity);
    initialize_fraction_history();
    window_time_ghosted.emplace_back(owned_dofs, relevant_dofs, communicator);
    update_observables();
    return window_time_ghosted.back();
  }

  template <int dim>
  ThermalState
  ThermalModel<dim>::save_state() const
  {
    return state;
  }

  template <int dim>
  void
  ThermalModel<dim>::restore_state(const ThermalState &saved)
  {
    if (saved.enthalpy.locally_owned_elements() != owned_dofs)
      throw SolverError("restore_state: the state belongs to another mesh or partition (" +
                        std::to_string(saved.enthalpy.size()) + " unknowns, the model has " +
                        std::to_string(owned_dofs.size()) + ")");
    if (saved.fraction_time.size() != fraction_history.n_fractions() ||
        saved.window_time.size() != fraction_history.n_windows())
      throw SolverError("restore_state: the state tracks other solid fractions or windows");
    state = saved;
    update_observables();
    previous_boundary_time       = state.time;
    previous_temperature_ghosted = temperature_ghosted;
  }

  template <int dim>
  void
  ThermalModel<dim>::pack_state(Vector &y) const
  {
    y.reinit(owned_state, communicator);
    const unsigned int n = lumped_volume.size();
    std::copy(state.enthalpy.begin(), state.enthalpy.begin() + n, y.begin());
    if (owns_heat_entry)
      y.begin()[n] = state.heat_received / heat_capacity_scale;
  }

  template <int dim>
  void
  ThermalModel<dim>::update_history(const double t, const Vector &temperature_now)
  {
    // The liquidus and solidus of the path (the solidus is where its g_s
    // reaches 1), crossed within the accepted step (history_time, t]:
    // linear interpolation in T between the two ends of the step.
    const unsigned int n = lumped_volume.size();
    const double t_old   = history_time;
    for (unsigned int k = 0; k < n; ++k)
    {
      if (metal_volume[k] <= 0.)
        continue;
      const double before = history_temperature.begin()[k];
      const double after  = temperature_now.begin()[k];
      for (const bool liquidus : { true, false })
      {
        double &value          = (liquidus ? step_liquidus_time : step_solidus_time).begin()[k];
        const double threshold = liquidus ? path->liquidus() : path->solidus();
        if (value < 0. && after <= threshold)
          value = before <= threshold
                      ? t_old
                      : t_old + (before - threshold) / (before - after) * (t - t_old);
      }
    }
    history_temperature = temperature_now;
    history_time        = t;
  }

  template <int dim>
  void
  ThermalModel<dim>::update_observables()
  {
    // Own vectors: the observables never touch the Newton solver's data.
    Vector temperature(owned_dofs, communicator), solid(owned_dofs, communicator),
        dtdt(owned_dofs, communicator), y;
    pack_state(y);
    Vector rate(owned_state, communicator);
    compute_temperature(y, temperature);
    const unsigned int n = lumped_volume.size();
    bool finite          = true;
    for (unsigned int k = 0; k < n; ++k)
      finite = finite && std::isfinite(temperature.begin()[k]);
    if (Utilities::MPI::min(finite ? 1 : 0, communicator) == 0)
      throw SolverError(failure_report("the temperature is not finite (NaN or infinity)",
                                       previous_boundary_time,
                                       state.time,
                                       state.time,
                                       ""));
    implicit_function(state.time, y, rate);
    for (unsigned int k = 0; k < n; ++k)
    {
      const double t   = temperature.begin()[k];
      solid.begin()[k] = enthalpy_relation[k].solid_fraction(t);
      dtdt.begin()[k] =
          reference_capacity / enthalpy_relation[k].apparent_capacity(t) * rate.begin()[k];
    }
    temperature_ghosted      = temperature;
    solid_fraction_ghosted   = solid;
    temperature_rate_ghosted = dtdt;
    liquidus_time_ghosted    = state.liquidus_time;
    solidus_time_ghosted     = state.solidus_time;
    for (unsigned int f = 0; f < fraction_time_ghosted.size(); ++f)
      fraction_time_ghosted[f] = state.fraction_time[f];
    for (unsigned int w = 0; w < window_time_ghosted.size(); ++w)
      window_time_ghosted[w] = state.window_time[w];
  }

  template <int dim>
  std::string
  ThermalModel<dim>::failure_report(const std::string &reason,
                                    const double t_start,
                                    const double t_end,
                                    const double t_reached,
                                    const std::string &hint) const
  {
    std::ostringstream out;
    out << "time integration stopped at t = " << t_reached << " s (macro step [" << t_start
        << ", " << t_end << "] s, Time/End time = " << parameters.time.end_time
        << " s): " << reason << "\n  last step dt = " << solver_statistics.last_step
        << " s; SUNDIALS counters of the macro step: " << solver_statistics.summary();
    if (!hint.empty())
      out << "\n  hint: " << hint;
    return out.str();
  }

  template <int dim>
  void
  ThermalModel<dim>::advance_to(const double end_time)
  {
    advance(end_time, {});
  }

  template <int dim>
  void
  ThermalModel<dim>::observe_interpolated(const double t,
                                          const Vector &y,
                                          const SolverStatistics &live)
  {
    const ThermalState boundary = state;
    const unsigned int n        = lumped_volume.size();
    std::copy(y.begin(), y.begin() + n, state.enthalpy.begin());
    state.heat_received =
        Utilities::MPI::sum(owns_heat_entry ? y.begin()[n] : 0., communicator) *
        heat_capacity_scale;
    state.time          = t;
    state.liquidus_time = step_liquidus_time;
    state.solidus_time  = step_solidus_time;
    state.fraction_time = step_fraction_time;
    state.window_time   = step_window_time;
    state.statistics    = live;
    update_observables();
    notify_observers();
    state = boundary;
  }

  template <int dim>
  void
  ThermalModel<dim>::advance(const double end_time, const std::vector<double> &output_times)
  {
    const double t_start = state.time;
    if (!(end_time > t_start))
      throw SolverError("advance_to(" + std::to_string(end_time) +
                        " s): the model is already at t = " + std::to_string(t_start) + " s");
    const auto &time = parameters.time;
    ArkodeStepper::Settings settings;
    settings.relative_tolerance        = time.relative_tolerance;
    settings.absolute_tolerance        = time.absolute_tolerance;
    settings.method_order              = time.method_order;
    settings.maximum_steps             = time.maximum_steps;
    settings.maximum_newton_iterations = time.maximum_nonlinear_iterations;
    settings.fixed_step                = time.fixed_step;
    settings.minimum_step =
        time.minimum_step > 0. ? time.minimum_step : 1e-14 * time.end_time;
    // Stage predictor (docs/macro.md, section 3).
    const std::map<std::string, int> predictors = {
      { "trivial", 0 }, { "maximum order", 1 }, { "variable order", 2 }, { "cutoff order", 3 }
    };
    settings.predictor = predictors.at(time.predictor);

    std::unique_ptr<ArkodeStepper> stepper;
    ArkodeStepper::Callbacks callbacks;
    callbacks.rhs = [this](const double t, const Vector &y, Vector &f)
    { return implicit_function(t, y, f); };
    callbacks.setup =
        [this](const double, const Vector &y, const double gamma, const bool ok, bool &updated)
    {
      updated = true;
      return setup_newton_matrix(y, gamma, ok);
    };
    callbacks.solve = [this](const double gamma, const Vector &r, Vector &x)
    { return solve_newton_system(gamma, r, x); };
    Vector step_temperature(owned_dofs, communicator);
    Vector dense_state;
    callbacks.accepted_step = [&](const double t, const double, const Vector &y)
    {
      compute_temperature(y, step_temperature);
      if (fraction_history.n_fractions() + fraction_history.n_windows() > 0)
      {
        // The tracked fractions on ARKode's dense output at the ends of
        // equal pieces of the step, linear within each piece: a long step
        // through the eutectic plateau is not one straight line.
        const double t_old = history_time;
        double t0          = t_old;
        for (unsigned int piece = 1; piece <= dense_pieces; ++piece)
        {
          const double t1 = piece == dense_pieces ? t : t_old + (t - t_old) * piece / dense_pieces;
          if (piece < dense_pieces)
          {
            if (dense_state.size() != y.size())
              dense_state.reinit(y);
            stepper->interpolate(t1, dense_state);
          }
          const Vector &y1 = piece < dense_pieces ? dense_state : y;
          fraction_history.update(
              t0, t1, history_enthalpy.begin(), y1.begin(), step_fraction_time, step_window_time);
          std::copy(y1.begin(), y1.begin() + lumped_volume.size(), history_enthalpy.begin());
          t0 = t1;
        }
      }
      update_history(t, step_temperature);
    };
    const double wall_start = wall_clock();
    callbacks.output        = [&](const double t, const Vector &y)
    {
      SolverStatistics live = state.statistics;
      const auto c          = stepper->running_counters();
      live.time             = t;
      live.last_step        = c.last_step;
      live.n_steps += c.steps;
      live.n_step_attempts += c.attempts;
      live.n_error_test_failures += c.error_test_failures;
      live.n_nonlinear_iterations += c.newton_iterations;
      live.n_nonlinear_convergence_failures += c.newton_failures;
      live.n_rhs_evaluations += c.rhs_evaluations;
      live.n_jacobian_setups += solver_statistics.n_jacobian_setups;
      live.n_linear_solves += solver_statistics.n_linear_solves;
      live.n_linear_iterations += solver_statistics.n_linear_iterations;
      live.n_recoverable_failures += solver_statistics.n_recoverable_failures;
      live.wall_time += wall_clock() - wall_start;
      observe_interpolated(t, y, live);
    };

    // The history of this macro step starts from the state's; it is only
    // committed with the step.
    compute_temperature(state.enthalpy, history_temperature);
    history_time                      = t_start;
    step_liquidus_time                = state.liquidus_time;
    step_solidus_time                 = state.solidus_time;
    history_enthalpy                  = state.enthalpy;
    step_fraction_time                = state.fraction_time;
    step_window_time                  = state.window_time;
    solver_statistics                 = SolverStatistics();
    const Vector temperature_at_start = temperature_ghosted;
    failure_message.clear();

    Vector y;
    pack_state(y);
    stepper = std::make_unique<ArkodeStepper>(settings, callbacks, communicator);
    double next_step = 0.;
    std::string failure;
    try
    {
      next_step = stepper->advance(t_start, end_time, state.next_step, y, output_times);
    }
    catch (const SolverError &error)
    {
      failure = failure_message.empty() ? error.what() : failure_message;
    }
    const auto &c                                      = stepper->counters();
    solver_statistics.n_steps                          = c.steps;
    solver_statistics.n_step_attempts                  = c.attempts;
    solver_statistics.n_error_test_failures            = c.error_test_failures;
    solver_statistics.n_nonlinear_iterations           = c.newton_iterations;
    solver_statistics.n_nonlinear_convergence_failures = c.newton_failures;
    solver_statistics.n_rhs_evaluations                = c.rhs_evaluations;
    solver_statistics.last_step                        = c.last_step;
    if (failure.empty() && !failure_message.empty())
      failure = failure_message;
    if (!failure.empty())
    {
      // The hint only where it can help: too many steps, or steps that fail
      // the error test or Newton down to the minimum step.
      std::string hint;
      if (c.flag == -1)
        hint = "raise Time/Maximum steps (per macro step), or loosen Time/Relative tolerance "
               "or Time/Absolute tolerance";
      else if (c.flag == -3 || c.flag == -4)
        hint = "loosen Time/Relative tolerance or Time/Absolute tolerance, lower Time/Minimum "
               "step, or refine the mesh";
      update_observables();
      throw SolverError(failure_report(failure, t_start, end_time, c.time_reached, hint));
    }

    // Commit the macro step.
    previous_boundary_time       = t_start;
    previous_temperature_ghosted = temperature_at_start;
    const unsigned int n         = lumped_volume.size();
    std::copy(y.begin(), y.begin() + n, state.enthalpy.begin());
    state.heat_received =
        Utilities::MPI::sum(owns_heat_entry ? y.begin()[n] : 0., communicator) *
        heat_capacity_scale;
    state.time          = end_time;
    state.next_step     = next_step;
    state.liquidus_time = step_liquidus_time;
    state.solidus_time  = step_solidus_time;
    state.fraction_time = step_fraction_time;
    state.window_time   = step_window_time;
    auto &s             = state.statistics;
    s.time              = end_time;
    s.last_step         = c.last_step;
    s.n_steps += c.steps;
    s.n_step_attempts += c.attempts;
    s.n_error_test_failures += c.error_test_failures;
    s.n_nonlinear_iterations += c.newton_iterations;
    s.n_nonlinear_convergence_failures += c.newton_failures;
    s.n_rhs_evaluations += c.rhs_evaluations;
    s.n_jacobian_setups += solver_statistics.n_jacobian_setups;
    s.n_linear_solves += solver_statistics.n_linear_solves;
    s.n_linear_iterations += solver_statistics.n_linear_iterations;
    s.n_recoverable_failures += solver_statistics.n_recoverable_failures;
    s.wall_time += wall_clock() - wall_start;
    update_observables();
  }

  template <int dim>
  void
  ThermalModel<dim>::notify_observers() const
  {
    for (const auto &observer : observers)
      observer(*this);
  }

  template <int dim>
  double
  ThermalModel<dim>::macro_step() const
  {
    const auto &time = parameters.time;
    return time.macro_step > 0. ? time.macro_step : time.end_time;
  }

  template <int dim>
  void
  ThermalModel<dim>::run()
  {
    reset_to_initial_state();
    notify_observers();
    run_from_current_state();
  }

  template <int dim>
  void
  ThermalModel<dim>::run_from_current_state(const Observer &after_step)
  {
    const auto &time = parameters.time;
    // Boundaries and output times are k * interval (never accumulated sums),
    // so that any loop over the same boundaries agrees bit for bit.
    const double step    = macro_step();
    const double eps     = 1e-12 * time.end_time;
    const auto at_output = [&](const double t)
    {
      const double k = std::round(t / time.output_interval);
      return std::abs(t - k * time.output_interval) <= eps;
    };
    for (unsigned long k = std::lround(state.time / step) + 1; state.time < time.end_time; ++k)
    {
      const bool last     = k * step >= time.end_time - eps;
      const double t_next = last ? time.end_time : k * step;
      std::vector<double> inside;
      for (unsigned long j = std::lround(std::floor(state.time / time.output_interval)) + 1;
           j * time.output_interval < t_next - eps;
           ++j)
        if (j * time.output_interval > state.time + eps)
          inside.push_back(j * time.output_interval);
      advance(t_next, inside);
      if (last || at_output(t_next))
        notify_observers();
      if (after_step)
        after_step(*this);
    }
  }

  template <int dim>
  double
  ThermalModel<dim>::total_enthalpy() const
  {
    double sum           = 0.;
    const unsigned int n = lumped_volume.size();
    for (unsigned int k = 0; k < n; ++k)
      sum += reference_capacity * lumped_volume[k] * state.enthalpy.begin()[k];
    return Utilities::MPI::sum(sum, communicator);
  }

  template <int dim>
  double
  ThermalModel<dim>::heat_received() const
  {
    return state.heat_received;
  }

  template <int dim>
  double
  ThermalModel<dim>::solid_volume() const
  {
    double sum           = 0.;
    const unsigned int n = lumped_volume.size();
    for (unsigned int k = 0; k < n; ++k)
      sum += metal_volume[k] * solid_fraction_ghosted(owned_dofs.nth_index_in_set(k));
    return Utilities::MPI::sum(sum, communicator);
  }

  template <int dim>
  double
  ThermalModel<dim>::front_position() const
  {
    const auto &g              = parameters.geometry;
    const double cross_section = (dim == 2) ? g.width : g.width * g.depth;
    return solid_volume() / cross_section;
  }

  template <int dim>
  std::vector<ProbeValue>
  ThermalModel<dim>::probe_values() const
  {
    constexpr unsigned int n_fields = 5;
    std::vector<double> values(n_fields * probes.size(), 0.);
    const MappingQ1<dim> mapping;
    for (unsigned int p = 0; p < probes.size(); ++p)
      if (probes[p].found_here)
      {
        const Quadrature<dim> at_point(probes[p].reference_point);
        FEValues<dim> fe_values(mapping, fe, at_point, update_values | update_gradients);
        fe_values.reinit(probes[p].cell);
        std::vector<double> temperature(1), rate(1);
        std::vector<Tensor<1, dim>> gradient(1);
        fe_values.get_function_values(temperature_ghosted, temperature);
        fe_values.get_function_values(temperature_rate_ghosted, rate);
        fe_values.get_function_gradients(temperature_ghosted, gradient);
        const double g           = gradient[0].norm();
        values[n_fields * p]     = temperature[0];
        values[n_fields * p + 1] = probes[p].cell->material_id() == material_id::metal
                                       ? path->solid_fraction(temperature[0])
                                       : 0.;
        values[n_fields * p + 2] = -rate[0];
        values[n_fields * p + 3] = g;
        values[n_fields * p + 4] = g > 1e-12 ? std::abs(rate[0]) / g : 0.;
      }
    Utilities::MPI::sum(values, communicator, values);
    std::vector<ProbeValue> result(probes.size());
    for (unsigned int p = 0; p < probes.size(); ++p)
      result[p] = { values[n_fields * p],
                    values[n_fields * p + 1],
                    values[n_fields * p + 2],
                    values[n_fields * p + 3],
                    values[n_fields * p + 4] };
    return result;
  }

  template class ThermalModel<2>;
  template class ThermalModel<3>;
} // namespace hottear::macro
