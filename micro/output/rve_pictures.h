#pragma once

#include <micro/solid/solid_state.h>
#include <micro/topology/topology.h>

#include <string>
#include <vector>

namespace hottear::micro
{
  /** What an RVE picture shows. */
  struct SvgOptions
  {
    /** Width of the drawing in pixels (height follows the box). */
    double width_px = 800;
    /** Number the grains (readable up to a few hundred grains). */
    bool label_grains = false;
    /** Draw the Voronoi cell outlines under the solid. */
    bool draw_cells = true;
    /**
     * Per channel: a solid bridge (empty: none). When given, grains of
     * clusters of two or more are shaded by cluster, single grains light
     * grey, and bridges are drawn as solid between the nuclei.
     */
    std::vector<char> bridged;
  };

  /**
   * SVG of the RVE: liquid films between the solid grains (the cells
   * shrunk to their solid polygons), cell outlines, the box, a scale bar
   * and a caption with N, the boundary kind and the solid fraction.
   */
  void
  write_svg(const Topology &topology,
            const SolidState &state,
            const std::string &file_name,
            const SvgOptions &options = {});

  /**
   * VTU (ParaView) of the RVE: one polygon cell per grain's solid with
   * cell data grain_id, orientation_rad and solid_fraction, and one line
   * cell per channel with channel_id, length_m, half_width_m.
   */
  void
  write_vtu(const Topology &topology, const SolidState &state, const std::string &file_name);
} // namespace hottear::micro
