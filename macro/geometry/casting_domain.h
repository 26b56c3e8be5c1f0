#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>

#include <macro/thermal/thermal_parameters.h>

#include <set>
#include <string>

namespace hottear::macro
{
  /**
   * The distributed mesh of a casting and its mould (p4est), with its
   * material ids (metal/mould, geometry/casting_geometry.h) and boundary ids,
   * built from the Geometry entries of a scene. It lives outside the physics
   * so that the thermal model and the mechanics share one mesh and one
   * partition: construct it once, hand the same std::shared_ptr to every
   * model (ThermalModel(parameters, domain, ...), later the mechanics).
   *
   * The mesh is never refined or repartitioned after construction, so the
   * locally owned cells (and hence the DoF partition of every model built on
   * it with the same element) are fixed for the life of the run.
   */
  template <int dim> class CastingDomain
  {
  public:
    /**
     * Builds the mesh named by @p geometry on @p communicator. Throws
     * InputError naming the entry (missing mesh file, ambiguous material tags).
     */
    CastingDomain(const ThermalParameters::Geometry &geometry, const MPI_Comm communicator);

    const dealii::parallel::distributed::Triangulation<dim> &
    get_triangulation() const
    {
      return triangulation;
    }
    MPI_Comm
    get_communicator() const
    {
      return triangulation.get_communicator();
    }
    const ThermalParameters::Geometry &
    geometry() const
    {
      return geometry_parameters;
    }
    /** Boundary ids present on the mesh (same on every rank). */
    const std::set<dealii::types::boundary_id> &
    boundary_ids() const
    {
      return mesh_boundary_ids;
    }
    /** "the casting mesh" or "the mesh in Geometry/Mesh file = PATH": for messages. */
    const std::string &
    description() const
    {
      return mesh_description;
    }

  private:
    ThermalParameters::Geometry geometry_parameters;
    dealii::parallel::distributed::Triangulation<dim> triangulation;
    std::set<dealii::types::boundary_id> mesh_boundary_ids;
    std::string mesh_description;
  };
} // namespace hottear::macro
