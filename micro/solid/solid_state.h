#pragma once

#include <micro/channel/channel_element.h>
#include <micro/topology/topology.h>

#include <array>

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
   * grain's unwrapped frame): corner k starts face k, the same clipping
   * as solid_faces(). Its face lengths close the solid contour; a face that
   * vanished (strongly non-uniform g) contributes no corner.
   */
  std::vector<Point>
  solid_polygon(const Topology &topology, const SolidState &state, unsigned grain);

  /**
   * The solid faces of every channel and boundary face: the sides of each
   * grain's solid, the intersection of its cell with the half-planes at
   * distance sqrt(g_k) H_k from the nucleus parallel to each edge. Their
   * lengths close every grain's solid contour (sum L_k n_k = 0) for any
   * solid fractions; a face whose offset line lies beyond its neighbours'
   * intersection has vanished (length 0).
   */
  struct SolidFaces
  {
    /** Per channel: where the faces of grain a and of grain b lie along it (from vertex i). */
    std::vector<std::array<FaceExtent, 2>> channel;
    /** Per boundary face: the length of the solid face on the side, metres. */
    std::vector<double> boundary_length;
  };

  /** The solid faces of @p state (half-plane clipping of every cell). */
  SolidFaces
  solid_faces(const Topology &topology, const SolidState &state);
} // namespace hottear::micro
