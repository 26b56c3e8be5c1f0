#pragma once

#include <micro/topology/topology.h>

#include <vector>

namespace hottear::micro
{
  /**
   * How far each grain has solidified: the solid fraction g of every
   * elementary triangle. The two mirror triangles of a channel share one
   * value (both faces of a film move together), so g is stored per channel
   * and per boundary face. Independent of how it was computed (uniform
   * stand-in here; the solidification model later).
   */
  struct SolidState
  {
    /** g of the two triangles of each channel, in (0, 1]. */
    std::vector<double> channel_solid_fraction;
    /** g of the triangle of each boundary face, in (0, 1]. */
    std::vector<double> face_solid_fraction;
  };

  /** Every triangle at solid fraction @p g in (0, 1]; InputError otherwise. */
  SolidState
  uniform_solid_state(const Topology &topology, double g);

  /** Film half-width h = H (1 - sqrt g) of a triangle of height @p height, metres. */
  double
  half_width(double height, double g);

  /** Interface length before corner rounding, L = L_tot sqrt g, metres. */
  double
  interface_length(double length, double g);

  /** Solid fraction of the RVE: sum over triangles of g A_triangle / box area. */
  double
  solid_fraction(const Topology &topology, const SolidState &state);

  /**
   * The solid part of grain @p g: the polygon bounded by its faces offset
   * to distance sqrt(g_k) H_k from the nucleus (counter-clockwise, in the
   * grain's unwrapped frame). Its face lengths close the solid contour.
   */
  std::vector<Point>
  solid_polygon(const Topology &topology, const SolidState &state, unsigned grain);
} // namespace hottear::micro
