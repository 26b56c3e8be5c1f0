#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <macro/base/exceptions.h>
#include <macro/geometry/casting_geometry.h>

#include <cmath>
#include <fstream>
#include <set>

namespace hottear::macro
{
  namespace
  {
    /** Splits @p length into cells of about @p cell_size (at least one). */
    void
    append_steps(const double length, const double cell_size, std::vector<double> &steps)
    {
      if (length <= 0.)
        return;
      const unsigned int n =
          std::max(1u, static_cast<unsigned int>(std::lround(length / cell_size)));
      for (unsigned int i = 0; i < n; ++i)
        steps.push_back(length / n);
    }

    template <int dim>
    void
    make_slab(const ThermalParameters::Geometry &geometry, dealii::Triangulation<dim> &tria)
    {
      const double cell_size = geometry.length / geometry.cells_along_length;
      std::vector<unsigned int> repetitions(dim);
      dealii::Point<dim> top_right;
      const double extents[3] = { geometry.length, geometry.width, geometry.depth };
      for (unsigned int d = 0; d < dim; ++d)
      {
        repetitions[d] =
            std::max(1u, static_cast<unsigned int>(std::lround(extents[d] / cell_size)));
        top_right[d] = extents[d];
      }
      dealii::GridGenerator::subdivided_hyper_rectangle(
          tria, repetitions, dealii::Point<dim>(), top_right, /*colorize=*/true);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(material_id::metal);
    }

    /**
     * A bar [0,L]x[0,W] with a feeder [L/2-F/2, L/2+F/2]x[W, W+H] on top, in a
     * mould of thickness t on every side but the feeder top. The mesh lines
     * follow every interface, so material ids are exact.
     */
    template <int dim>
    void
    make_casting(const ThermalParameters::Geometry &g, dealii::Triangulation<dim> &tria)
    {
      const double h  = g.width / g.cells_across_width;
      const double x0 = 0.5 * (g.length - g.feeder_width);
      std::vector<std::vector<double>> steps(dim);
      append_steps(g.mould_thickness, h, steps[0]);
      append_steps(x0, h, steps[0]);
      append_steps(g.feeder_width, h, steps[0]);
      append_steps(x0, h, steps[0]);
      append_steps(g.mould_thickness, h, steps[0]);
      append_steps(g.mould_thickness, h, steps[1]);
      append_steps(g.width, h, steps[1]);
      append_steps(g.feeder_height, h, steps[1]);
      if (dim == 3)
      {
        append_steps(g.mould_thickness, h, steps[2]);
        append_steps(g.depth, h, steps[2]);
        append_steps(g.mould_thickness, h, steps[2]);
      }
      dealii::Point<dim> bottom_left, top_right;
      bottom_left[0] = -g.mould_thickness;
      top_right[0]   = g.length + g.mould_thickness;
      bottom_left[1] = -g.mould_thickness;
      top_right[1]   = g.width + g.feeder_height;
      if (dim == 3)
      {
        bottom_left[2] = -g.mould_thickness;
        top_right[2]   = g.depth + g.mould_thickness;
      }
      dealii::GridGenerator::subdivided_hyper_rectangle(tria, steps, bottom_left, top_right, false);

      const double tiny = 1e-9 * g.length;
      for (const auto &cell : tria.active_cell_iterators())
      {
        const auto c         = cell->center();
        const bool in_depth  = (dim == 2) || (c[dim - 1] > 0. && c[dim - 1] < g.depth);
        const bool in_bar    = c[0] > 0. && c[0] < g.length && c[1] > 0. && c[1] < g.width;
        const bool in_feeder = c[0] > x0 && c[0] < x0 + g.feeder_width && c[1] > g.width &&
                               c[1] < g.width + g.feeder_height;
        cell->set_material_id((in_depth && (in_bar || in_feeder)) ? material_id::metal
                                                                  : material_id::mould);
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
          {
            const auto fc         = cell->face(f)->center();
            const bool feeder_top = std::abs(fc[1] - (g.width + g.feeder_height)) < tiny &&
                                    cell->material_id() == material_id::metal;
            cell->face(f)->set_boundary_id(feeder_top ? 1 : 0);
          }
      }
    }

    template <int dim>
    void
    read_gmsh(const ThermalParameters::Geometry &geometry, dealii::Triangulation<dim> &tria)
    {
      std::ifstream in(geometry.mesh_file);
      if (!in)
        throw InputError("Geometry/Mesh file = " + geometry.mesh_file +
                         ": cannot open the file (check the path; it is read relative to the "
                         "working directory)");
      dealii::GridIn<dim> grid_in(tria);
      try
      {
        grid_in.read_msh(in);
      }
      catch (const std::exception &error)
      {
        throw InputError("Geometry/Mesh file = " + geometry.mesh_file +
                         ": not a readable Gmsh mesh of dimension " + std::to_string(dim) + " (" +
                         error.what() + ")");
      }
      // Gmsh physical tags are positive: tag 1 (or none, 0) = metal, 2 = mould.
      // A mesh with both 0 and 1 was tagged "0 = metal, 1 = mould" (the old
      // help text): refuse it instead of turning the mould into metal.
      bool has_0 = false, has_1 = false;
      for (const auto &cell : tria.active_cell_iterators())
      {
        has_0 = has_0 || cell->material_id() == 0;
        has_1 = has_1 || cell->material_id() == 1;
      }
      if (has_0 && has_1)
        throw InputError("Geometry/Mesh file = " + geometry.mesh_file +
                         ": cells have physical tags 0 and 1, which is ambiguous (untagged "
                         "cells count as metal); tag the metal 1 and the mould 2");
      for (const auto &cell : tria.active_cell_iterators())
      {
        const auto id = cell->material_id();
        if (id == 0 || id == 1)
          cell->set_material_id(material_id::metal);
        else if (id == 2)
          cell->set_material_id(material_id::mould);
        else
          throw InputError("Geometry/Mesh file = " + geometry.mesh_file +
                           ": a cell has physical tag " + std::to_string(id) +
                           "; use 1 for the metal and 2 for the mould");
      }
    }
  } // namespace

  template <int dim>
  void
  make_casting_mesh(const ThermalParameters::Geometry &geometry,
                    dealii::Triangulation<dim> &triangulation)
  {
    if (geometry.dimension != dim)
      throw InputError("Geometry/Dimension = " + std::to_string(geometry.dimension) +
                       " does not match the model's dimension " + std::to_string(dim));
    if (geometry.type == "slab")
      make_slab(geometry, triangulation);
    else if (geometry.type == "casting")
      make_casting(geometry, triangulation);
    else if (geometry.type == "gmsh")
      read_gmsh(geometry, triangulation);
    else
      throw InputError("Geometry/Type = " + geometry.type + ": use slab, casting or gmsh");
    triangulation.refine_global(geometry.global_refinement);
  }

  template void
  make_casting_mesh<2>(const ThermalParameters::Geometry &, dealii::Triangulation<2> &);
  template void
  make_casting_mesh<3>(const ThermalParameters::Geometry &, dealii::Triangulation<3> &);
} // namespace hottear::macro
