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
    /**
     * Corner rounding (docs/theory.md section 8): per vertex, the radius r_c
     * (m, > 0, +infinity allowed) of the circular arcs that replace the
     * grain corners meeting there, tangent to both faces. Each arc is capped
     * so that it takes at most half of either face. Empty: sharp corners
     * (no rounding, the state of the uniform stand-in and of scenes without
     * Solidification/Corner rounding).
     */
    std::vector<double> corner_radius;
    /**
     * With corner rounding: each channel's pipe radius r_p is the mean of
     * the corner radii at its two vertices (SolidFaces::pipe_radius) instead
     * of ChannelMaterial::pipe_radius (Material/Pipe radius = auto).
     */
    bool pipe_radius_from_corners = false;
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

  /**
   * Solid fraction of the RVE: sum over triangles of g A_triangle, minus the
   * solid the rounded corners remove (rounded_corner_area() of every grain
   * corner), over the box area.
   */
  double
  solid_fraction(const Topology &topology, const SolidState &state);

  /**
   * Solid removed when the corner of interior angle @p angle (radians, in
   * (0, pi)) is replaced by an arc of radius @p radius (m) tangent to both
   * faces: r^2 [cot(theta/2) - (pi - theta)/2] (the kite between the corner
   * and the two tangent points minus the sector of the arc), m^2.
   */
  double
  rounded_corner_area(double radius, double angle);

  /**
   * One rounded corner of a grain's solid, in the grain's unwrapped frame:
   * the arc of radius @p radius about @p centre from the tangent point
   * @p start on the face before the corner to @p end on the face after it
   * (counter-clockwise). @p cut = radius cot(theta/2) is what each of the
   * two faces lost.
   */
  struct RoundedCorner
  {
    Point centre = Point::Zero(), start = Point::Zero(), end = Point::Zero();
    /** Interior angle theta of the sharp corner, radians. */
    double angle = 0;
    /** Radius actually used (the vertices' r_c, capped by the faces), m. */
    double radius = 0;
    double cut    = 0;
    /** Solid removed, rounded_corner_area(radius, angle), m^2. */
    double area = 0;
  };

  /** The rounded corners of grain @p grain, counter-clockwise (empty without corner rounding). */
  std::vector<RoundedCorner>
  rounded_corners(const Topology &topology, const SolidState &state, unsigned grain);

  /**
   * The solid part of grain @p g: the polygon bounded by its faces offset
   * to distance sqrt(g_k) H_k from the nucleus (counter-clockwise, in the
   * grain's unwrapped frame): corner k starts face k, the same clipping
   * as solid_faces(). Its face lengths close the solid contour; a face that
   * vanished (strongly non-uniform g) contributes no corner. With corner
   * rounding each corner is replaced by its arc, sampled every 5 degrees
   * at most (the outline of the pictures).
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
    /**
     * Per channel: where the faces of grain a and of grain b lie along it
     * (from vertex i), up to the sharp corners. With corner rounding these
     * are still the lever lengths of the pressure forces and swept volumes:
     * the pressure of a vertex pocket on an arc, and the volume the arc
     * sweeps, equal those of the two cut-off pieces of face it replaces
     * (docs/theory.md section 8), so the contours keep closing.
     */
    std::vector<std::array<FaceExtent, 2>> channel;
    /** Per boundary face: the length of the solid face on the side, metres. */
    std::vector<double> boundary_length;
    /**
     * Per channel: the flat parts of the two faces (the film between them),
     * shortened by radius cot(theta/2) at every rounded corner. Empty
     * without corner rounding (the film is then @p channel).
     */
    std::vector<std::array<FaceExtent, 2>> film;
    /**
     * Per channel: pipe radius r_p, the mean of the corner radii at its two
     * vertices (each the mean of the arcs of the grains meeting there), m.
     * Empty unless SolidState::pipe_radius_from_corners.
     */
    std::vector<double> pipe_radius;
  };

  /** The solid faces of @p state (half-plane clipping of every cell, then corner rounding). */
  SolidFaces
  solid_faces(const Topology &topology, const SolidState &state);

  /**
   * The overlap of the films of channel @p channel after the relative
   * tangential displacement @p delta_t: channel_overlap() of the flat parts
   * of its faces when corners are rounded, @p overlap itself otherwise. The
   * lubrication coefficients C1, C2, C3 (and the L_c -> 0 rule) take this
   * overlap; the lever lengths L_ia... of the forces stay those of @p overlap.
   */
  ChannelOverlap
  film_overlap(const SolidFaces &faces,
               unsigned channel,
               double delta_t,
               const ChannelOverlap &overlap);

  /**
   * @p material with the pipe radius of channel @p channel when the faces
   * carry per-channel pipe radii (SolidState::pipe_radius_from_corners);
   * @p material unchanged otherwise.
   */
  ChannelMaterial
  channel_material(const ChannelMaterial &material, const SolidFaces &faces, unsigned channel);
} // namespace hottear::micro
