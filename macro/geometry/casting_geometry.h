#pragma once

#include <deal.II/grid/tria.h>

#include <macro/thermal/thermal_parameters.h>

namespace hottear::macro
{
  /** Material ids of the casting model's cells. */
  namespace material_id
  {
    /** The alloy that solidifies. */
    constexpr dealii::types::material_id metal = 0;
    /** The mould: heat conduction only. */
    constexpr dealii::types::material_id mould = 1;
  } // namespace material_id

  /**
   * Fills the empty @p triangulation with the mesh that @p geometry asks for
   * (built-in slab or casting-in-mould, or a Gmsh file), refined Global
   * refinement times, with material ids metal/mould and the boundary ids
   * documented at the Geometry/Type entry. Throws InputError naming the entry
   * (missing or unreadable Mesh file, unknown material ids in it).
   */
  template <int dim>
  void
  make_casting_mesh(const ThermalParameters::Geometry &geometry,
                    dealii::Triangulation<dim> &triangulation);
} // namespace hottear::macro
