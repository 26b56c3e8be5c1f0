#pragma once

#include <micro/solidification/alloy.h>

namespace hottear::micro
{
  /**
   * Corner rounding of the grains at the vertices (spec granular-model.md
   * section 2, reconstructed; docs/theory.md section 8): the corners are
   * replaced by arcs of radius r_c = Gamma / Delta T tangent to both faces
   * (Gibbs-Thomson), Delta T = T_L(c_0) - T the undercooling below the
   * liquidus of the nominal composition.
   */
  struct CornerRoundingParameters
  {
    /** Round the corners (Solidification/Corner rounding). Off: sharp polygons. */
    bool enabled = false;
    /**
     * Give every channel the pipe radius r_p of its corners, the mean of the
     * arcs at its two vertices (Material/Pipe radius = auto), instead of the
     * mechanics' one explicit radius.
     */
    bool pipe_radius_from_corners = false;
  };

  /**
   * Gibbs-Thomson corner radius r_c = Gamma / (T_L - T) at @p temperature
   * (K), with T_L = T_m + m c_0 the liquidus of the nominal composition, m.
   * +infinity at and above the liquidus (the faces then cap the arcs).
   * Decreases monotonically as T falls.
   */
  double
  gibbs_thomson_corner_radius(const AlloyParameters &alloy, double temperature);
} // namespace hottear::micro
