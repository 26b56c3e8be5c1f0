#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>

#include <macro/geometry/casting_geometry.h>
#include <macro/output/mechanics_output.h>

#include <cmath>
#include <functional>

namespace hottear::macro
{
  using namespace dealii;

  namespace
  {
    const char *component_names[6] = { "xx", "yy", "zz", "xy", "xz", "yz" };
    const unsigned int component_index[6][2] = { { 0, 0 }, { 1, 1 }, { 2, 2 },
                                                  { 0, 1 }, { 0, 2 }, { 1, 2 } };

    /** The tensor components a dim-D output shows: xx, yy, xy (2-D) or all six. */
    template <int dim>
    std::vector<unsigned int>
    shown_components()
    {
      if (dim == 2)
        return { 0, 1, 3 };
      return { 0, 1, 2, 3, 4, 5 };
    }
  } // namespace

  template <int dim>
  MechanicsOutput<dim>::MechanicsOutput(const StaggeredCasting<dim> &casting) : casting(casting)
  {
    const auto &thermal        = casting.thermal();
    const auto &dof_handler    = thermal.get_dof_handler();
    const MPI_Comm comm        = thermal.get_triangulation().get_communicator();
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const MappingQ1<dim> mapping;
    for (const auto &coordinates : thermal.get_parameters().output.probe_points)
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
      const unsigned int owner = Utilities::MPI::min(probe.found_here ? rank : n_ranks, comm);
      probe.found_here         = probe.found_here && owner == rank;
      probes.push_back(probe);
    }
  }

  template <int dim>
  std::string
  MechanicsOutput<dim>::probe_columns(const unsigned int p) const
  {
    const std::string probe = ",probe" + std::to_string(p);
    std::string columns;
    for (const unsigned int k : shown_components<dim>())
      columns += probe + "_strain_rate_" + component_names[k] + "_per_s";
    columns += probe + "_liquid_pressure_Pa" + probe + "_cavitation_margin_Pa" + probe +
               "_rdg_critical_strain_rate_per_s" + probe + "_brittle_strain" + probe +
               "_stress_xx_Pa" + probe + "_stress_yy_Pa" + probe + "_csc";
    return columns;
  }

  template <int dim>
  std::vector<std::vector<double>>
  MechanicsOutput<dim>::probe_values() const
  {
    const auto mechanics = casting.mechanics().probe_values();
    const auto *feeding  = casting.feeding();
    const MPI_Comm comm  = casting.thermal().get_triangulation().get_communicator();
    constexpr unsigned int n_scalars = 4;
    std::vector<double> scalars(n_scalars * probes.size(), 0.);
    for (unsigned int p = 0; p < probes.size(); ++p)
      if (probes[p].found_here)
      {
        const Quadrature<dim> at_point(probes[p].reference_point);
        FEValues<dim> values(casting.thermal().get_fe(), at_point, update_values);
        values.reinit(probes[p].cell);
        std::vector<double> v(1);
        if (feeding != nullptr)
        {
          values.get_function_values(feeding->pressure(), v);
          scalars[n_scalars * p] = v[0];
          values.get_function_values(feeding->cavitation_margin(), v);
          scalars[n_scalars * p + 1] = v[0];
          // The critical rate is -1 where undefined: take the nearest node's.
        }
        // Nearest vertex for the fields that are not smooth (-1 = undefined).
        unsigned int nearest = 0;
        for (const unsigned int k : probes[p].cell->vertex_indices())
          if (probes[p].reference_point.distance(GeometryInfo<dim>::unit_cell_vertex(k)) <
              probes[p].reference_point.distance(GeometryInfo<dim>::unit_cell_vertex(nearest)))
            nearest = k;
        const auto node = probes[p].cell->vertex_dof_index(nearest, 0);
        scalars[n_scalars * p + 2] = feeding != nullptr ? feeding->critical_strain_rate()(node) : -1.;
        scalars[n_scalars * p + 3] = casting.csc().csc()(node);
      }
    Utilities::MPI::sum(scalars, comm, scalars);
    std::vector<std::vector<double>> rows(probes.size());
    for (unsigned int p = 0; p < probes.size(); ++p)
    {
      for (const unsigned int k : shown_components<dim>())
        rows[p].push_back(
            mechanics[p].strain_rate[component_index[k][0]][component_index[k][1]]);
      rows[p].push_back(feeding != nullptr ? scalars[n_scalars * p] : std::nan(""));
      rows[p].push_back(feeding != nullptr ? scalars[n_scalars * p + 1] : std::nan(""));
      rows[p].push_back(scalars[n_scalars * p + 2]);
      rows[p].push_back(mechanics[p].brittle_strain);
      rows[p].push_back(mechanics[p].stress[0][0]);
      rows[p].push_back(mechanics[p].stress[1][1]);
      rows[p].push_back(scalars[n_scalars * p + 3]);
    }
    return rows;
  }

  template <int dim>
  void
  MechanicsOutput<dim>::add_fields(DataOut<dim> &data_out) const
  {
    const auto &mechanics   = casting.mechanics();
    const auto &thermal     = casting.thermal();
    const auto &dof_handler = thermal.get_dof_handler();
    const MPI_Comm comm     = thermal.get_triangulation().get_communicator();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    const IndexSet &owned = dof_handler.locally_owned_dofs();

    // Nodal displacement on the thermal numbering (zero in the mould).
    nodal_fields.clear();
    cell_fields.clear();
    nodal_fields.reserve(dim + 6);
    cell_fields.reserve(40);
    std::vector<TrilinosWrappers::MPI::Vector> displacement(dim);
    for (auto &component : displacement)
      component.reinit(owned, comm);
    for (const auto &cell : mechanics.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
      {
        const typename DoFHandler<dim>::active_cell_iterator scalar_cell(
            &thermal.get_triangulation(), cell->level(), cell->index(), &dof_handler);
        for (const unsigned int v : cell->vertex_indices())
        {
          const auto node = scalar_cell->vertex_dof_index(v, 0);
          if (owned.is_element(node))
            for (unsigned int c = 0; c < dim; ++c)
              displacement[c](node) =
                  mechanics.displacement()(cell->vertex_dof_index(v, c, cell->active_fe_index()));
        }
      }
    static const char *axes[3] = { "x", "y", "z" };
    for (unsigned int c = 0; c < dim; ++c)
    {
      displacement[c].compress(VectorOperation::insert);
      nodal_fields.emplace_back(owned, relevant, comm);
      nodal_fields.back() = displacement[c];
      data_out.add_data_vector(nodal_fields.back(), std::string("displacement_") + axes[c] + "_m");
    }

    const auto add_cell = [&](const std::string &name,
                              const std::function<double(const MaterialPointState &)> &f) {
      cell_fields.push_back(mechanics.cell_means(f));
      data_out.add_data_vector(cell_fields.back(), name, DataOut<dim>::type_cell_data);
    };
    for (const unsigned int k : shown_components<dim>())
    {
      const unsigned int i = component_index[k][0], j = component_index[k][1];
      add_cell(std::string("stress_") + component_names[k] + "_Pa",
               [i, j](const MaterialPointState &s) { return s.stress[i][j]; });
      add_cell(std::string("strain_") + component_names[k],
               [i, j](const MaterialPointState &s) { return s.strain[i][j]; });
      add_cell(std::string("strain_rate_") + component_names[k] + "_per_s",
               [i, j](const MaterialPointState &s) { return s.strain_rate[i][j]; });
    }
    if (dim == 2)
      add_cell("stress_zz_Pa", [](const MaterialPointState &s) { return s.stress[2][2]; });
    add_cell("von_mises_stress_Pa", [](const MaterialPointState &s) {
      return std::sqrt(1.5) * deviator(s.stress).norm();
    });
    add_cell("brittle_range_strain",
             [](const MaterialPointState &s) { return s.brittle_strain; });
    add_cell("equivalent_viscoplastic_strain",
             [](const MaterialPointState &s) { return s.equivalent_viscoplastic_strain; });
    add_cell("coherent", [](const MaterialPointState &s) { return s.coherent ? 1. : 0.; });

    if (const auto *feeding = casting.feeding())
    {
      data_out.add_data_vector(feeding->pressure(), "liquid_pressure_Pa");
      data_out.add_data_vector(feeding->pressure_drop(), "pressure_drop_Pa");
      data_out.add_data_vector(feeding->cavitation_margin(), "cavitation_margin_Pa");
      data_out.add_data_vector(feeding->node_state(), "feeding_state");
      data_out.add_data_vector(feeding->critical_strain_rate(), "rdg_critical_strain_rate_per_s");
    }
    data_out.add_data_vector(casting.csc().csc(), "csc");
  }

  template class MechanicsOutput<2>;
  template class MechanicsOutput<3>;
} // namespace hottear::macro
