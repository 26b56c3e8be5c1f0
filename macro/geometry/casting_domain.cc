#include <macro/geometry/casting_domain.h>
#include <macro/geometry/casting_geometry.h>

namespace hottear::macro
{
  template <int dim>
  CastingDomain<dim>::CastingDomain(const ThermalParameters::Geometry &geometry,
                                    const MPI_Comm communicator)
      : geometry_parameters(geometry), triangulation(communicator)
  {
    make_casting_mesh<dim>(geometry, triangulation);
    // The coarse mesh is complete on every rank, so this is the same everywhere.
    for (const auto &cell : triangulation.cell_iterators_on_level(0))
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          mesh_boundary_ids.insert(cell->face(f)->boundary_id());
    mesh_description = geometry.type == "gmsh"
                           ? "the mesh in Geometry/Mesh file = " + geometry.mesh_file
                           : "the " + geometry.type + " mesh";
  }

  template class CastingDomain<2>;
  template class CastingDomain<3>;
} // namespace hottear::macro
