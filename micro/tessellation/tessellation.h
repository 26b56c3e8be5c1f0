#pragma once

#include <micro/microstructure/nuclei.h>
#include <micro/topology/topology.h>

namespace hottear::micro
{
  /** Controls of the Voronoi tessellation. */
  struct TessellationOptions
  {
    /**
     * Voronoi edges shorter than this fraction of the mean nucleus spacing
     * sqrt(box area / N) are contracted to a point: exactly co-circular
     * nuclei then share one vertex (4+ grains meet there) and the network
     * holds no channel far shorter than the coalescence distance.
     */
    double edge_tolerance = 1e-9;
  };

  /**
   * Voronoi tessellation of @p nuclei (CGAL Delaunay triangulation -> dual)
   * and its grain network.
   *
   * - BoundaryKind::box: cells clipped exactly to the box by mirroring the
   *   nuclei near each side; vertices on the sides carry side bits.
   * - BoundaryKind::periodic: CGAL's Periodic_2_Delaunay_triangulation_2 on
   *   the (square) box; the triangulation must be valid in one sheet.
   *
   * Throws InputError for input the user can fix (duplicate nuclei, a
   * nucleus outside the box, a non-square periodic box, too few nuclei for a
   * one-sheet periodic triangulation) and TessellationError if the network
   * fails its own consistency checks.
   */
  Topology
  tessellate(const Nuclei &nuclei, BoundaryKind boundary, const TessellationOptions &options = {});

  namespace internal
  {
    Topology
    tessellate_box(const Nuclei &nuclei, const TessellationOptions &options);
    Topology
    tessellate_periodic(const Nuclei &nuclei, const TessellationOptions &options);
    /**
     * Throws InputError naming the first pair of nuclei that coincide or lie
     * within @p tolerance of each other in both coordinates (closer than the
     * rounding of the mirror images or periodic images can resolve).
     */
    void
    check_distinct(const std::vector<Point> &positions,
                   double tolerance,
                   const std::string &origin);
  } // namespace internal
} // namespace hottear::micro
