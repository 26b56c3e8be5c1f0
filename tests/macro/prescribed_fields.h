#pragma once
// A slab of metal with temperature and solid fraction prescribed as nodal
// fields: how the mechanics and feeding tests drive the models without the
// thermal model (the fields the thermal model would hand over).

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <macro/geometry/casting_geometry.h>

#include <functional>
#include <vector>

namespace hottear::macro::test_fields
{
  template <int dim> struct PrescribedFields
  {
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    /**
     * [0, length] x [0, width] (x [0, width]) in cells x rows cells, boundary
     * ids 0 left, 1 right, 2 bottom, 3 top (4, 5 in z), every cell metal.
     * @p warp (optional) moves the vertices afterwards.
     */
    PrescribedFields(const double length,
                     const double width,
                     const unsigned int cells,
                     const unsigned int rows,
                     const MPI_Comm communicator = MPI_COMM_WORLD,
                     const std::function<dealii::Point<dim>(const dealii::Point<dim> &)> &warp = {})
        : triangulation(communicator), fe(1), dof_handler(triangulation)
    {
      std::vector<unsigned int> repetitions(dim, rows);
      repetitions[0] = cells;
      dealii::Point<dim> top;
      top[0] = length;
      for (unsigned int d = 1; d < dim; ++d)
        top[d] = width;
      dealii::GridGenerator::subdivided_hyper_rectangle(
          triangulation, repetitions, dealii::Point<dim>(), top, true);
      if (warp)
        dealii::GridTools::transform(warp, triangulation);
      for (const auto &cell : triangulation.active_cell_iterators())
        cell->set_material_id(material_id::metal);
      dof_handler.distribute_dofs(fe);
      owned = dof_handler.locally_owned_dofs();
      dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    }

    /** A ghosted nodal field with values f(x). */
    Vector
    field(const std::function<double(const dealii::Point<dim> &)> &f) const
    {
      Vector owned_values(owned, triangulation.get_communicator());
      dealii::VectorTools::interpolate(
          dof_handler, dealii::ScalarFunctionFromFunctionObject<dim>(f), owned_values);
      Vector ghosted(owned, relevant, triangulation.get_communicator());
      ghosted = owned_values;
      return ghosted;
    }

    Vector
    constant(const double value) const
    {
      return field([value](const dealii::Point<dim> &) { return value; });
    }

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    dealii::FE_Q<dim> fe;
    dealii::DoFHandler<dim> dof_handler;
    dealii::IndexSet owned, relevant;
  };
} // namespace hottear::macro::test_fields
