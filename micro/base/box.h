#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

namespace hottear::micro
{
  /** A point or vector in the plane, in metres. */
  using Point = Eigen::Vector2d;

  /** The four sides of the rectangular RVE [0, width] x [0, height]. */
  enum class Side : unsigned
  {
    left   = 0,
    right  = 1,
    bottom = 2,
    top    = 3
  };

  /** Bit of side @p s in a side mask (a vertex on a corner has two bits). */
  constexpr unsigned
  side_bit(const Side s)
  {
    return 1u << static_cast<unsigned>(s);
  }

  /** Name of a side as used in scenes and output files. */
  std::string
  side_name(Side s);

  /** Outward unit normal of side @p s. */
  Point
  outward_normal(Side s);

  constexpr std::array<Side, 4> all_sides = { { Side::left, Side::right, Side::bottom, Side::top } };

  /** How the RVE is closed at its sides. */
  enum class BoundaryKind
  {
    /** Cells clipped to the rectangle; boundary vertices lie on the sides. */
    box,
    /** Opposite sides identified (a torus); no boundary faces. */
    periodic
  };

  /** The RVE rectangle [0, width] x [0, height], in metres. */
  struct Box
  {
    double width  = 0;
    double height = 0;

    double
    area() const
    {
      return width * height;
    }

    /** Coordinate of side @p s (x for left/right, y for bottom/top). */
    double
    side_coordinate(const Side s) const
    {
      switch (s)
      {
      case Side::left:
      case Side::bottom:
        return 0.;
      case Side::right:
        return width;
      case Side::top:
      default:
        return height;
      }
    }

    /** Signed distance of @p p inside from side @p s (negative outside). */
    double
    distance_inside(const Point &p, const Side s) const
    {
      switch (s)
      {
      case Side::left:
        return p.x();
      case Side::right:
        return width - p.x();
      case Side::bottom:
        return p.y();
      case Side::top:
      default:
        return height - p.y();
      }
    }

    bool
    contains(const Point &p) const
    {
      return p.x() >= 0 && p.x() <= width && p.y() >= 0 && p.y() <= height;
    }
  };
} // namespace hottear::micro
