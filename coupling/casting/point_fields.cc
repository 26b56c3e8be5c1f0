#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>

#include <macro/geometry/casting_geometry.h>

#include <coupling/casting/point_fields.h>

#include <algorithm>

namespace hottear::coupling
{
  using namespace dealii;

  template <int dim>
  PointFields<dim>::PointFields(const macro::StaggeredCasting<dim> &casting,
                                const double ambient_pressure)
      : casting(casting), ambient_pressure(ambient_pressure)
  {
  }

  template <int dim>
  bool
  PointFields<dim>::add(const std::array<double, 3> &location)
  {
    const auto &dofs    = casting.thermal().get_dof_handler();
    const MPI_Comm comm = casting.thermal().get_triangulation().get_communicator();
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    Point<dim> point;
    for (unsigned int d = 0; d < dim; ++d)
      point[d] = location[d];
    Located l;
    try
    {
      const auto found = GridTools::find_active_cell_around_point(MappingQ1<dim>(), dofs, point);
      if (found.first.state() == IteratorState::valid && found.first->is_locally_owned() &&
          found.first->material_id() == macro::material_id::metal)
      {
        l.here      = true;
        l.cell      = found.first;
        l.reference = GeometryInfo<dim>::project_to_unit_cell(found.second);
      }
    }
    catch (...)
    {
      // Not in this rank's part of the mesh.
    }
    const unsigned int owner = Utilities::MPI::min(l.here ? rank : n_ranks, comm);
    l.here                   = l.here && owner == rank;
    if (owner == n_ranks)
      return false;
    located.push_back(l);
    return true;
  }

  template <int dim>
  std::vector<PointValues>
  PointFields<dim>::evaluate() const
  {
    constexpr unsigned int n = 8;
    const auto &thermal      = casting.thermal();
    const auto &mechanics    = casting.mechanics();
    const auto *feeding      = casting.feeding();
    const MPI_Comm comm      = thermal.get_triangulation().get_communicator();
    std::vector<double> values(n * located.size(), 0.);
    const MappingQ1<dim> mapping;
    const FEValuesExtractors::Vector u(0);
    for (unsigned int p = 0; p < located.size(); ++p)
      if (located[p].here)
      {
        const Quadrature<dim> at(located[p].reference);
        FEValues<dim> scalar(mapping, thermal.get_fe(), at, update_values);
        scalar.reinit(located[p].cell);
        std::vector<double> v(1);
        scalar.get_function_values(thermal.temperature(), v);
        values[n * p + 0] = v[0];
        scalar.get_function_values(thermal.solid_fraction(), v);
        values[n * p + 1] = v[0];
        if (feeding)
        {
          scalar.get_function_values(feeding->pressure(), v);
          values[n * p + 5] = v[0];
        }
        else
          values[n * p + 5] = ambient_pressure;
        scalar.get_function_values(casting.csc().csc(), v);
        values[n * p + 7] = v[0];
        const typename DoFHandler<dim>::active_cell_iterator cell(
            &thermal.get_triangulation(),
            located[p].cell->level(),
            located[p].cell->index(),
            &mechanics.get_dof_handler());
        FEValues<dim> vector_values(mapping, cell->get_fe(), at, update_gradients);
        vector_values.reinit(cell);
        std::vector<SymmetricTensor<2, dim>> rate(1);
        vector_values[u].get_function_symmetric_gradients(mechanics.velocity(), rate);
        values[n * p + 2] = rate[0][0][0];
        values[n * p + 3] = rate[0][1][1];
        values[n * p + 4] = rate[0][0][1];
        const auto *states = mechanics.cell_states(located[p].cell);
        double brittle     = 0.;
        for (unsigned int q = 0; q < mechanics.n_quadrature_points(); ++q)
          brittle += states[q].brittle_strain / mechanics.n_quadrature_points();
        values[n * p + 6] = brittle;
      }
    Utilities::MPI::sum(values, comm, values);
    std::vector<PointValues> result(located.size());
    for (unsigned int p = 0; p < located.size(); ++p)
    {
      const double *v          = &values[n * p];
      result[p].temperature    = v[0];
      result[p].solid_fraction = v[1];
      result[p].strain_rate    = { { v[2], v[3], v[4] } };
      result[p].liquid_pressure = v[5];
      result[p].brittle_strain = v[6];
      result[p].csc            = v[7];
    }
    return result;
  }

  template <int dim>
  std::vector<std::array<double, 3>>
  PointFields<dim>::metal_cell_centres() const
  {
    const auto &tria = casting.thermal().get_triangulation();
    std::vector<std::array<double, 3>> mine;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == macro::material_id::metal)
      {
        std::array<double, 3> c{ { 0., 0., 0. } };
        for (unsigned int d = 0; d < dim; ++d)
          c[d] = cell->center()[d];
        mine.push_back(c);
      }
    std::vector<std::array<double, 3>> all;
    for (const auto &part : Utilities::MPI::all_gather(tria.get_communicator(), mine))
      all.insert(all.end(), part.begin(), part.end());
    std::sort(all.begin(), all.end());
    return all;
  }

  template class PointFields<2>;
  template class PointFields<3>;
} // namespace hottear::coupling
