#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"
#include "network_checks.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  Nuclei
  random_nuclei(const unsigned n, const std::uint64_t seed, const double separation = 0.3)
  {
    RandomNucleiParameters p;
    p.n_grains           = n;
    p.seed               = seed;
    p.minimum_separation = separation;
    return generate_random_nuclei(p);
  }
} // namespace

TEST(BoxTessellation, RandomRveIsAValidClippedVoronoiNetwork)
{
  for (const std::uint64_t seed : { 1u, 2u, 3u })
  {
    const auto topology = tessellate(random_nuclei(200, seed), BoundaryKind::box);
    EXPECT_EQ(topology.n_grains(), 200u);
    expect_valid_geometry(topology);
    expect_sides_covered(topology);
    EXPECT_EQ(euler_characteristic(topology), 2);
    EXPECT_EQ(topology.triangles.size(), 2 * topology.n_channels() + topology.n_boundary_faces());
    // Random nuclei are in general position: only triple junctions inside.
    for (const auto &v : topology.vertices)
      if (v.sides == 0)
        {
          EXPECT_EQ(v.n_grains, 3u);
        }
  }
}

TEST(BoxTessellation, PoissonNucleiWithoutHardCore)
{
  // No minimum separation: larger cells near the sides need more mirrors.
  const auto topology = tessellate(random_nuclei(500, 11, 0.0), BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
}

TEST(BoxTessellation, SameSeedGivesIdenticalTopology)
{
  // Bit for bit, even when the heap looks different between the two runs:
  // CGAL visits edges in an order that depends on memory addresses, and the
  // network must not (co-circular mirror pairs along the sides made it so).
  const auto a = tessellate(random_nuclei(300, 5), BoundaryKind::box);
  std::vector<std::vector<double>> clutter;
  for (unsigned k = 0; k < 200; ++k)
    clutter.emplace_back(17 + 13 * k, 1.);
  const auto b = tessellate(random_nuclei(300, 5), BoundaryKind::box);
  expect_identical_networks(a, b);
}

TEST(BoxTessellation, HexagonalLatticeGivesRegularHexagons)
{
  const double s      = 100e-6;
  const auto nuclei   = hexagonal_lattice(8, 8, s, false);
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
  const double edge = s / std::sqrt(3.);
  for (const auto &c : topology.channels)
  {
    EXPECT_NEAR(c.height, s / 2, 1e-12 * s);
    // Channels cut in half by the bottom and top sides (which run through
    // centres); the left and right sides pass through hexagon corners.
    const unsigned bottom_top = side_bit(Side::bottom) | side_bit(Side::top);
    const bool cut =
        (topology.vertices[c.vertices[0]].sides | topology.vertices[c.vertices[1]].sides) &
        bottom_top;
    EXPECT_NEAR(c.length, cut ? edge / 2 : edge, 1e-9 * s);
  }
  // Interior grains are regular hexagons: six corners, six channels, area (sqrt 3 / 2) s^2.
  unsigned n_hexagons = 0;
  for (unsigned g = 0; g < topology.n_grains(); ++g)
  {
    const auto &grain = topology.grains[g];
    bool interior     = true;
    for (const auto &e : grain.edges)
      interior = interior && !e.is_boundary;
    for (const unsigned v : grain.vertices)
      interior = interior && topology.vertices[v].sides == 0;
    if (!interior)
      continue;
    ++n_hexagons;
    EXPECT_EQ(grain.corners.size(), 6u);
    EXPECT_NEAR(cell_area(topology, g), std::sqrt(3.) / 2 * s * s, 1e-9 * s * s);
  }
  EXPECT_GT(n_hexagons, 30u);
}

TEST(BoxTessellation, SingleGrainFillsTheBox)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 2e-4, 1e-4 };
  nuclei.positions    = { Point(0.7e-4, 0.4e-4) };
  nuclei.orientations = { 0.1 };
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  EXPECT_EQ(topology.n_grains(), 1u);
  EXPECT_EQ(topology.n_channels(), 0u);
  EXPECT_EQ(topology.n_boundary_faces(), 4u);
  EXPECT_EQ(topology.n_vertices(), 4u);
  EXPECT_NEAR(cell_area(topology, 0), 2e-8, 1e-20);
  EXPECT_EQ(euler_characteristic(topology), 2);
  expect_sides_covered(topology);
}

TEST(BoxTessellation, TwoGrainsShareOneChannel)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 2e-4, 1e-4 };
  nuclei.positions    = { Point(0.5e-4, 0.5e-4), Point(1.5e-4, 0.5e-4) };
  nuclei.orientations = { 0.1, 0.2 };
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  ASSERT_EQ(topology.n_channels(), 1u);
  const auto &c = topology.channels[0];
  EXPECT_NEAR(c.length, 1e-4, 1e-18);
  EXPECT_NEAR(c.height, 0.5e-4, 1e-18);
  EXPECT_EQ(topology.vertices[c.vertices[0]].sides, side_bit(Side::bottom));
  EXPECT_EQ(topology.vertices[c.vertices[1]].sides, side_bit(Side::top));
  EXPECT_NEAR((topology.vertices[c.vertices[0]].position - Point(1e-4, 0)).norm(), 0., 1e-18);
  EXPECT_EQ(topology.vertices[c.vertices[0]].position.y(), 0.);
  expect_valid_geometry(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
}
