// Degenerate input: co-circular nuclei, very short edges, duplicates, nuclei
// on the sides and corners, nuclei outside the box.

#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"
#include "network_checks.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

TEST(Degenerate, SquareLatticeGivesFourGrainVertices)
{
  // Four co-circular nuclei around every interior vertex: the two Delaunay
  // triangles of each square share one circumcentre, which becomes one
  // vertex where four grains meet; diagonal neighbours share no channel.
  const unsigned n = 7;
  const double   a = 1e-4;
  const auto topology = tessellate(square_lattice(n, a, false), BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
  EXPECT_EQ(topology.n_channels(), 2 * n * (n - 1));
  EXPECT_EQ(topology.n_vertices(), (n - 1) * (n - 1) + 4 * (n - 1) + 4);
  for (const auto &v : topology.vertices)
    {
      const unsigned n_sides = __builtin_popcount(v.sides);
      EXPECT_EQ(v.n_grains, n_sides == 0 ? 4u : n_sides == 1 ? 2u : 1u);
    }
  for (const auto &c : topology.channels)
    {
      EXPECT_NEAR(c.length, a, 1e-12 * a);
      EXPECT_NEAR(c.height, a / 2, 1e-12 * a);
    }
}

TEST(Degenerate, SquareLatticeThroughCentresHasHalfAndQuarterCells)
{
  // Nuclei on the sides and on the corners: their mirror images are
  // themselves, so their cells are clipped explicitly.
  const unsigned n = 5;
  const double   a = 1e-4;
  const auto topology = tessellate(square_lattice(n, a, true), BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
  unsigned n_quarter = 0, n_half = 0, n_full = 0;
  for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const double area = cell_area(topology, g) / (a * a);
      if (std::abs(area - 0.25) < 1e-12)
        ++n_quarter;
      else if (std::abs(area - 0.5) < 1e-12)
        ++n_half;
      else if (std::abs(area - 1.) < 1e-12)
        ++n_full;
    }
  EXPECT_EQ(n_quarter, 4u);
  EXPECT_EQ(n_half, 4 * (n - 1));
  EXPECT_EQ(n_full, (n - 1) * (n - 1));
  // Nuclei on a side see it at H = 0.
  for (const auto &f : topology.boundary_faces)
    EXPECT_EQ(f.height, 0.);
  for (const auto &c : topology.channels)
    EXPECT_NEAR(c.height, a / 2, 1e-12 * a);
}

TEST(Degenerate, HexagonalLatticeOnTheSides)
{
  // The hexagonal-lattice tests put the box sides through grain centres.
  const auto topology = tessellate(hexagonal_lattice(5, 6, 1e-4, false), BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
}

TEST(Degenerate, NearlyCocircularNucleiGiveAShortEdgeOrOneVertex)
{
  const double a = 1e-4;
  for (const double shift : {1e-18, 1e-10})
    {
      auto nuclei = square_lattice(4, a, false);
      nuclei.positions[5].x() += shift; // breaks one co-circular quadruple by `shift` metres
      const auto topology = tessellate(nuclei, BoundaryKind::box);
      expect_valid_geometry(topology, 1e-12);
      EXPECT_EQ(euler_characteristic(topology), 2);
      double shortest = 1;
      for (const auto &c : topology.channels)
        shortest = std::min(shortest, c.length);
      if (shift == 1e-18) // below the edge tolerance (1e-9 of the spacing = 1e-13 m)
        {
          EXPECT_NEAR(shortest, a, 1e-6 * a);
          EXPECT_EQ(topology.n_channels(), 2u * 4 * 3);
        }
      else
        {
          EXPECT_GT(shortest, 1e-12);
          EXPECT_LT(shortest, 1e-9);
          EXPECT_GT(topology.n_channels(), 2u * 4 * 3);
        }
    }
}

TEST(Degenerate, EdgeToleranceContractsShortChannels)
{
  const double a = 1e-4;
  auto nuclei    = square_lattice(4, a, false);
  nuclei.positions[5].x() += 1e-10; // channel of length ~1e-10 m
  TessellationOptions coarse;
  coarse.edge_tolerance = 1e-5; // 1e-9 m at this spacing
  const auto contracted = tessellate(nuclei, BoundaryKind::box, coarse);
  const auto exact      = tessellate(nuclei, BoundaryKind::box);
  EXPECT_EQ(contracted.n_channels(), 2u * 4 * 3);
  EXPECT_GT(exact.n_channels(), contracted.n_channels());
  // Contraction moves the merged vertex by up to the tolerance (1e-9 m here).
  expect_valid_geometry(contracted, 1e-9, 1e-5);
  EXPECT_EQ(euler_characteristic(contracted), 2);
}

TEST(Degenerate, DuplicateNucleiAreNamed)
{
  Nuclei nuclei;
  nuclei.box          = Box{1e-3, 1e-3};
  nuclei.positions    = {Point(1e-4, 1e-4), Point(5e-4, 5e-4), Point(1e-4, 1e-4)};
  nuclei.orientations = {0, 0, 0};
  for (const auto kind : {BoundaryKind::box, BoundaryKind::periodic})
    EXPECT_NE(message_of<InputError>([&] { tessellate(nuclei, kind); })
                .find("nuclei 0 and 2 coincide at (0.0001, 0.0001) m"),
              std::string::npos);
}

TEST(Degenerate, PeriodicImagesThatCoincideAreDuplicates)
{
  Nuclei nuclei;
  nuclei.box          = Box{1e-3, 1e-3};
  nuclei.positions    = {Point(0, 3e-4), Point(1e-3, 3e-4), Point(5e-4, 5e-4)};
  nuclei.orientations = {0, 0, 0};
  EXPECT_NE(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::periodic); })
              .find("nuclei 0 and 1 coincide"),
            std::string::npos);
}

TEST(Degenerate, NucleusOutsideTheBoxIsNamed)
{
  Nuclei nuclei;
  nuclei.box          = Box{1e-3, 1e-3};
  nuclei.positions    = {Point(1e-4, 1e-4), Point(5e-4, 1.5e-3)};
  nuclei.orientations = {0, 0};
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
            "nuclei: nucleus 1 at (0.0005, 0.0015) m lies outside the box [0, 0.001] x [0, 0.001] m.");
}

TEST(Degenerate, NucleusOnACorner)
{
  Nuclei nuclei;
  nuclei.box          = Box{1e-4, 1e-4};
  nuclei.positions    = {Point(0, 0), Point(0.6e-4, 0.3e-4), Point(0.3e-4, 0.8e-4),
                         Point(1e-4, 1e-4)};
  nuclei.orientations = {0, 0, 0, 0};
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
}

TEST(Degenerate, EmptyNucleiAndBadBox)
{
  Nuclei nuclei;
  nuclei.box = Box{1e-3, 1e-3};
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
            "nuclei: no nuclei; an RVE needs at least 1 grain.");
  nuclei.box          = Box{0, 1e-3};
  nuclei.positions    = {Point(0, 0)};
  nuclei.orientations = {0};
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
            "nuclei: Box width = 0 m and Box height = 0.001 m: both must be positive lengths.");
}
