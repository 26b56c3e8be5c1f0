#pragma once

// Geometric checks every tessellation must pass, shared by the box,
// periodic and degenerate tests.

#include <micro/topology/topology.h>

#include <gtest/gtest.h>

#include <cmath>

namespace hottear::micro::testing
{
  /** Distance from @p p to the line through @p a and @p b. */
  inline double
  distance_to_line(const Point &p, const Point &a, const Point &b)
  {
    const Point d = (b - a).normalized();
    const Point r = p - a;
    return std::abs(r.x() * d.y() - r.y() * d.x());
  }

  inline double
  total_cell_area(const Topology &topology)
  {
    double area = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      area += cell_area(topology, g);
    return area;
  }

  /**
   * Every corner is its vertex (moved by whole periods on a torus): grains
   * sharing a vertex agree on where it is, so the cells tile the RVE.
   */
  inline void
  expect_corners_at_vertices(const Topology &topology)
  {
    const double size = std::sqrt(topology.box.area());
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto &grain = topology.grains[g];
      for (std::size_t k = 0; k < grain.corners.size(); ++k)
      {
        const Point d = grain.corners[k] - topology.vertices[grain.vertices[k]].position;
        const Point whole(std::round(d.x() / topology.box.width) * topology.box.width,
                          std::round(d.y() / topology.box.height) * topology.box.height);
        if (topology.boundary == BoundaryKind::box)
          ASSERT_EQ(d, Point(0, 0)) << "grain " << g << " corner " << k;
        else
          ASSERT_LT((d - whole).norm(), 1e-12 * size) << "grain " << g << " corner " << k;
      }
    }
  }

  /**
   * Cell areas sum to the box area; every channel is a perpendicular
   * bisector seen at the same distance H from both nuclei; the local
   * frame is right-handed; every interior vertex is equidistant from the
   * nuclei of the grains meeting there; triangles tile the cells.
   */
  inline void
  expect_valid_geometry(const Topology &topology,
                        const double relative = 1e-12,
                        const double position = 1e-9)
  {
    const double size = std::sqrt(topology.box.area());
    EXPECT_NEAR(total_cell_area(topology) / topology.box.area(), 1., relative);
    expect_corners_at_vertices(topology);

    double triangles = 0;
    for (const auto &t : topology.triangles)
      triangles += triangle_area(topology, t);
    EXPECT_NEAR(triangles / topology.box.area(), 1., relative);

    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const auto &ch   = topology.channels[c];
      const Point a    = topology.grains[ch.grains[0]].nucleus;
      const Point b    = topology.grains[ch.grains[1]].nucleus + ch.offset;
      const double H_a = distance_to_line(a, ch.end_points[0], ch.end_points[1]);
      const double H_b = distance_to_line(b, ch.end_points[0], ch.end_points[1]);
      ASSERT_NEAR(H_a, ch.height, position * size) << "channel " << c;
      ASSERT_NEAR(H_b, ch.height, position * size) << "channel " << c;
      ASSERT_NEAR((ch.end_points[1] - ch.end_points[0]).norm(), ch.length, 1e-12 * size);
      // t from i to j, (n, t) right-handed, n from a to b.
      ASSERT_NEAR((ch.end_points[1] - ch.end_points[0]).normalized().dot(ch.tangent), 1., 1e-6);
      ASSERT_NEAR(ch.normal.x() * ch.tangent.y() - ch.normal.y() * ch.tangent.x(), 1., 1e-12);
      ASSERT_GT((b - a).dot(ch.normal), 0.);
    }

    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto &grain = topology.grains[g];
      if (topology.boundary == BoundaryKind::box)
        for (const Point &corner : grain.corners)
        {
          ASSERT_GE(corner.x(), 0.);
          ASSERT_LE(corner.x(), topology.box.width);
          ASSERT_GE(corner.y(), 0.);
          ASSERT_LE(corner.y(), topology.box.height);
        }
      // Voronoi property: the nuclei across each channel are equidistant
      // from its end points.
      for (std::size_t k = 0; k < grain.edges.size(); ++k)
        if (!grain.edges[k].is_boundary)
        {
          const auto &ch    = topology.channels[grain.edges[k].index];
          const bool first  = ch.grains[0] == g;
          const Point other = first ? Point(topology.grains[ch.grains[1]].nucleus + ch.offset)
                                    : Point(topology.grains[ch.grains[0]].nucleus - ch.offset);
          const Point p     = grain.corners[k];
          ASSERT_NEAR((p - grain.nucleus).norm(), (p - other).norm(), position * size)
              << "grain " << g << " corner " << k;
        }
    }

    for (const auto &face : topology.boundary_faces)
    {
      const auto &p = topology.vertices[face.vertices[0]];
      const auto &q = topology.vertices[face.vertices[1]];
      ASSERT_TRUE(p.sides & side_bit(face.side));
      ASSERT_TRUE(q.sides & side_bit(face.side));
      ASSERT_NEAR(face.height,
                  topology.box.distance_inside(topology.grains[face.grain].nucleus, face.side),
                  1e-15 * size);
    }
    for (unsigned v = 0; v < topology.n_vertices(); ++v)
    {
      const auto &vertex = topology.vertices[v];
      for (const Side s : all_sides)
        if (vertex.sides & side_bit(s))
        {
          ASSERT_EQ(topology.box.distance_inside(vertex.position, s), 0.)
              << "vertex " << v << " flagged on the " << side_name(s) << " side";
        }
      const unsigned n_sides = __builtin_popcount(vertex.sides);
      ASSERT_GE(vertex.n_grains + n_sides, 3u) << "vertex " << v;
    }
  }

  /** Two networks are the same bit for bit: counts, positions, cells, channels. */
  inline void
  expect_identical_networks(const Topology &a, const Topology &b)
  {
    ASSERT_EQ(a.n_vertices(), b.n_vertices());
    ASSERT_EQ(a.n_channels(), b.n_channels());
    ASSERT_EQ(a.n_boundary_faces(), b.n_boundary_faces());
    for (unsigned v = 0; v < a.n_vertices(); ++v)
      ASSERT_EQ(a.vertices[v].position, b.vertices[v].position) << "vertex " << v;
    for (unsigned g = 0; g < a.n_grains(); ++g)
      {
        ASSERT_EQ(a.grains[g].vertices, b.grains[g].vertices) << "grain " << g;
        ASSERT_EQ(a.grains[g].corners, b.grains[g].corners) << "grain " << g;
      }
    for (unsigned c = 0; c < a.n_channels(); ++c)
      {
        ASSERT_EQ(a.channels[c].grains, b.channels[c].grains) << "channel " << c;
        ASSERT_EQ(a.channels[c].vertices, b.channels[c].vertices) << "channel " << c;
        ASSERT_EQ(a.channels[c].length, b.channels[c].length) << "channel " << c;
        ASSERT_EQ(a.channels[c].offset, b.channels[c].offset) << "channel " << c;
      }
  }

  /** Sum of boundary face lengths on each side equals the side length. */
  inline void
  expect_sides_covered(const Topology &topology)
  {
    std::array<double, 4> length = { 0, 0, 0, 0 };
    for (const auto &f : topology.boundary_faces)
      length[static_cast<unsigned>(f.side)] += f.length;
    EXPECT_NEAR(length[0], topology.box.height, 1e-12 * topology.box.height);
    EXPECT_NEAR(length[1], topology.box.height, 1e-12 * topology.box.height);
    EXPECT_NEAR(length[2], topology.box.width, 1e-12 * topology.box.width);
    EXPECT_NEAR(length[3], topology.box.width, 1e-12 * topology.box.width);
  }
} // namespace hottear::micro::testing
