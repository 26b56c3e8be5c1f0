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
#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <macro/base/exceptions.h>
#include <macro/geometry/casting_geometry.h>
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

    template <int dim>
    void
    arkode_error_handler(
        int error_code, const char *, const char *function, char *message, void *data)
    {
      if (error_code < 0)
        static_cast<ThermalModel<dim> *>(data)->record_arkode_error(error_code, function, message);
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
      : parameters(parameters), communicator(communicator), triangulation(communicator), fe(1),
        dof_handler(triangulation), path(std::move(path))
  {
    parameters.check();
    if (this->path == nullptr)
      throw InputError("ThermalModel: no solidification path given");
    reference_capacity = parameters.material.density * parameters.material.specific_heat;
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
    make_casting_mesh<dim>(parameters.geometry, triangulation);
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

    for (Vector *v : { &work_temperature, &work_product, &work_rhs, &work_solution })
      v->reinit(owned_dofs, communicator);
    for (Vector *v : { &temperature_ghosted,
                       &solid_fraction_ghosted,
                       &temperature_rate_ghosted,
                       &liquidus_time_ghosted,
                       &solidus_time_ghosted })
      v->reinit(owned_dofs, relevant_dofs, communicator);
    liquidus_time.reinit(owned_dofs, communicator);
    solidus_time.reinit(owned_dofs, communicator);
    liquidus_time = -1.;
    solidus_time  = -1.;
    previous_solid_fraction.reinit(owned_dofs, communicator);
    temperature_slope.assign(lumped_volume.size(), 1.);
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

    // The coarse mesh is complete on every rank, so this is the same everywhere.
    std::set<types::boundary_id> mesh_ids;
    for (const auto &cell : triangulation.cell_iterators_on_level(0))
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          mesh_ids.insert(cell->face(f)->boundary_id());
    const std::string mesh_name =
        parameters.geometry.type == "gmsh"
            ? "the mesh in Geometry/Mesh file = " + parameters.geometry.mesh_file
            : "the " + parameters.geometry.type + " mesh";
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
      compute_temperature(state, work_temperature);
      const unsigned int n = lumped_volume.size();
      bool finite          = true;
      for (unsigned int k = 0; k < n; ++k)
        finite = finite && std::isfinite(work_temperature.begin()[k]);
      if (Utilities::MPI::min(finite ? 1 : 0, communicator) == 0)
      {
        ++solver_statistics.n_recoverable_failures;
        return 1;
      }
      conduction.vmult(work_product, work_temperature);
      if (heat_source)
        assemble_source(t);

      const double *temperature = work_temperature.begin();
      const double *product     = work_product.begin();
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
  ThermalModel<dim>::setup_newton_matrix(const Vector &state, const double gamma)
  {
    try
    {
      compute_temperature(state, work_temperature);
      const unsigned int n = lumped_volume.size();
      newton_gamma         = gamma;
      newton_matrix.copy_from(conduction_free);
      for (unsigned int k = 0; k < n; ++k)
      {
        const double t       = work_temperature.begin()[k];
        temperature_slope[k] = reference_capacity / enthalpy_relation[k].apparent_capacity(t);
        if (!is_fixed[k])
        {
          const auto i = owned_dofs.nth_index_in_set(k);
          newton_matrix.add(
              i, i, reference_capacity * lumped_volume[k] / (gamma * temperature_slope[k]));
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
  ThermalModel<dim>::solve_newton_system(const Vector &rhs, Vector &solution)
  {
    // (I - gamma J) x = rhs with J = -(C M)^{-1} A D; with z = D x this is
    // the SPD system (A + C M / (gamma D)) z = C M rhs / gamma (eq. 14).
    try
    {
      const unsigned int n = lumped_volume.size();
      const double *r      = rhs.begin();
      double *x            = solution.begin();
      const double gamma   = newton_gamma;
      double *z_fixed      = work_solution.begin();
      for (unsigned int k = 0; k < n; ++k)
        z_fixed[k] = is_fixed[k] ? temperature_slope[k] * r[k] : 0.;
      conduction.vmult(work_product, work_solution);
      double *b = work_rhs.begin();
      for (unsigned int k = 0; k < n; ++k)
        b[k] = is_fixed[k]
                   ? 0.
                   : reference_capacity * lumped_volume[k] * r[k] / gamma - work_product.begin()[k];
      work_solution = 0.;
      if (linear_solver_type == "direct")
        direct_solver->solve(work_solution, work_rhs);
      else
      {
        SolverControl control(1000, parameters.linear_solver.reduction * work_rhs.l2_norm());
        SolverCG<Vector> cg(control);
        try
        {
          cg.solve(newton_matrix, work_solution, work_rhs, *amg);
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

      double *z = work_solution.begin();
      for (unsigned int k = 0; k < n; ++k)
        if (is_fixed[k])
        {
          x[k] = r[k];
          z[k] = temperature_slope[k] * r[k];
        }
        else
          x[k] = z[k] / temperature_slope[k];
      const double heat_flow_change = heat_flow_derivative * work_solution;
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
  ThermalModel<dim>::set_initial_state(Vector &state) const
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
    if (owns_heat_entry)
      y[n] = 0.;
  }

  template <int dim>
  void
  ThermalModel<dim>::record_arkode_error(const int code, const char *function, const char *message)
  {
    if (failure_message.empty())
      failure_message =
          std::string("ARKode error ") + std::to_string(code) + " in " + function + ": " + message;
  }

  template <int dim>
  void
  ThermalModel<dim>::update_statistics(void *mem)
  {
    long int value = 0;
    auto &s        = solver_statistics;
    ARKStepGetNumSteps(mem, &value);
    s.n_steps = value;
    ARKStepGetNumStepAttempts(mem, &value);
    s.n_step_attempts = value;
    ARKStepGetNumErrTestFails(mem, &value);
    s.n_error_test_failures = value;
    ARKStepGetNumNonlinSolvIters(mem, &value);
    s.n_nonlinear_iterations = value;
    ARKStepGetNumNonlinSolvConvFails(mem, &value);
    s.n_nonlinear_convergence_failures = value;
    long int explicit_evaluations      = 0;
    ARKStepGetNumRhsEvals(mem, &explicit_evaluations, &value);
    s.n_rhs_evaluations = value;
    double step         = 0.;
    ARKStepGetLastStep(mem, &step);
    s.last_step = step;
    s.wall_time = wall_clock() - wall_start;
  }

  template <int dim>
  std::string
  ThermalModel<dim>::failure_report(const std::string &reason) const
  {
    std::ostringstream out;
    out << "time integration stopped at t = " << current_time
        << " s (Time/End time = " << parameters.time.end_time << " s): " << reason
        << "\n  last step dt = " << solver_statistics.last_step
        << " s; SUNDIALS counters: " << solver_statistics.summary()
        << "\n  hint: loosen Time/Relative tolerance or Time/Absolute tolerance, raise "
           "Time/Maximum steps, or refine the mesh";
    return out.str();
  }

  template <int dim>
  void
  ThermalModel<dim>::record_output_step(const double t, const Vector &state)
  {
    const double expected =
        std::min(previous_time + parameters.time.output_interval, parameters.time.end_time);
    current_time     = t;
    state_now        = state;
    const bool first = (t == 0. && solver_statistics.n_steps == 0 && previous_time == 0.);

    compute_temperature(state, work_temperature);
    const unsigned int n = lumped_volume.size();
    Vector rate(owned_state, communicator);
    implicit_function(t, state, rate);
    Vector solid(owned_dofs, communicator), dtdt(owned_dofs, communicator);
    bool finite = true;
    for (unsigned int k = 0; k < n; ++k)
    {
      const double temperature = work_temperature.begin()[k];
      finite                   = finite && std::isfinite(temperature);
      const double gs          = enthalpy_relation[k].solid_fraction(temperature);
      solid.begin()[k]         = gs;
      temperature_slope[k] =
          reference_capacity / enthalpy_relation[k].apparent_capacity(temperature);
      dtdt.begin()[k] = temperature_slope[k] * rate.begin()[k];
      // Crossing times of liquidus and solidus, interpolated in T between steps.
      const double previous_t = temperature_ghosted.size() > 0 && !first
                                    ? temperature_ghosted(owned_dofs.nth_index_in_set(k))
                                    : temperature;
      if (metal_volume[k] > 0.)
        for (const bool liquidus : { true, false })
        {
          Vector &crossing       = liquidus ? liquidus_time : solidus_time;
          const double threshold = liquidus ? path->liquidus() : path->solidus();
          double &value          = crossing.begin()[k];
          if (value < 0. && temperature <= threshold)
            value = (first || previous_t <= threshold)
                        ? t
                        : previous_time + (previous_t - threshold) / (previous_t - temperature) *
                                              (t - previous_time);
        }
    }
    temperature_ghosted      = work_temperature;
    solid_fraction_ghosted   = solid;
    temperature_rate_ghosted = dtdt;
    liquidus_time_ghosted    = liquidus_time;
    solidus_time_ghosted     = solidus_time;
    previous_time            = t;

    if (arkode_memory != nullptr)
      update_statistics(arkode_memory);
    solver_statistics.time = t;

    if (Utilities::MPI::min(finite ? 1 : 0, communicator) == 0)
      throw SolverError(failure_report("the temperature is not finite (NaN or infinity)"));
    if (!failure_message.empty())
      throw SolverError(failure_report(failure_message));
    if (!first && t < expected - 1e-9 * parameters.time.end_time)
      throw SolverError(failure_report("ARKode returned before the output time " +
                                       std::to_string(expected) + " s"));

    for (const auto &observer : observers)
      observer(*this);
  }

  template <int dim>
  void
  ThermalModel<dim>::run()
  {
    const auto &time = parameters.time;
    using ARKode     = SUNDIALS::ARKode<Vector>;
    const typename ARKode::AdditionalData data(0.,
                                               time.end_time,
                                               time.initial_step,
                                               time.output_interval,
                                               1e-14 * time.end_time,
                                               time.method_order,
                                               time.maximum_nonlinear_iterations,
                                               false,
                                               false,
                                               false,
                                               3,
                                               time.absolute_tolerance,
                                               time.relative_tolerance);
    ARKode ode(data, communicator);
    ode.reinit_vector     = [&](Vector &v) { v.reinit(owned_state, communicator); };
    ode.implicit_function = [&](const double t, const Vector &y, Vector &f)
    { return implicit_function(t, y, f); };
    ode.jacobian_times_vector =
        [&](const Vector &v, Vector &jv, const double, const Vector &y, const Vector &) -> int
    {
      compute_temperature(y, work_temperature);
      const unsigned int n = lumped_volume.size();
      for (unsigned int k = 0; k < n; ++k)
        work_solution.begin()[k] =
            reference_capacity /
            enthalpy_relation[k].apparent_capacity(work_temperature.begin()[k]) * v.begin()[k];
      conduction.vmult(work_product, work_solution);
      for (unsigned int k = 0; k < n; ++k)
        jv.begin()[k] =
            is_fixed[k] ? 0. : -work_product.begin()[k] / (reference_capacity * lumped_volume[k]);
      const double change = heat_flow_derivative * work_solution;
      if (owns_heat_entry)
        jv.begin()[n] = change / heat_capacity_scale;
      return 0;
    };
    ode.jacobian_preconditioner_setup =
        [&](const double, const Vector &y, const Vector &, const int, int &jcur, const double gamma)
    {
      jcur = 1;
      return setup_newton_matrix(y, gamma);
    };
    ode.jacobian_preconditioner_solve = [&](const double,
                                            const Vector &,
                                            const Vector &,
                                            const Vector &r,
                                            Vector &z,
                                            const double,
                                            const double,
                                            const int) { return solve_newton_system(r, z); };
    ode.solve_linearized_system       = [&](SUNDIALS::SundialsOperator<Vector> &,
                                      SUNDIALS::SundialsPreconditioner<Vector> &,
                                      Vector &x,
                                      const Vector &b,
                                      const double) { return solve_newton_system(b, x); };
    ode.output_step                   = [&](const double t, const Vector &y, const unsigned int)
    { record_output_step(t, y); };
    ode.custom_setup = [&](void *mem)
    {
      arkode_memory = mem;
      ARKStepSetMaxNumSteps(mem, time.maximum_steps);
      ARKStepSetErrHandlerFn(mem, &arkode_error_handler<dim>, this);
      if (time.fixed_step > 0.)
        ARKStepSetFixedStep(mem, time.fixed_step);
      // Stage predictor (docs/macro.md, section 3): 0 trivial, 1 maximum
      // order, 2 variable order, 3 cutoff order.
      const std::map<std::string, int> predictors = {
        { "trivial", 0 }, { "maximum order", 1 }, { "variable order", 2 }, { "cutoff order", 3 }
      };
      ARKStepSetPredictorMethod(mem, predictors.at(time.predictor));
    };

    Vector state(owned_state, communicator);
    set_initial_state(state);
    wall_start    = wall_clock();
    previous_time = 0.;
    failure_message.clear();
    try
    {
      ode.solve_ode(state);
    }
    catch (const SolverError &)
    {
      arkode_memory = nullptr;
      throw;
    }
    catch (const ExceptionBase &error)
    {
      arkode_memory = nullptr;
      throw SolverError(failure_report(failure_message.empty() ? error.what() : failure_message));
    }
    arkode_memory = nullptr;
  }

  template <int dim>
  double
  ThermalModel<dim>::total_enthalpy() const
  {
    double sum           = 0.;
    const unsigned int n = lumped_volume.size();
    for (unsigned int k = 0; k < n; ++k)
      sum += reference_capacity * lumped_volume[k] * state_now.begin()[k];
    return Utilities::MPI::sum(sum, communicator);
  }

  template <int dim>
  double
  ThermalModel<dim>::heat_received() const
  {
    const double local = owns_heat_entry ? state_now.begin()[lumped_volume.size()] : 0.;
    return Utilities::MPI::sum(local, communicator) * heat_capacity_scale;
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
