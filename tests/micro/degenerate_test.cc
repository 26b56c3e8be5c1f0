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
  const unsigned n    = 7;
  const double a      = 1e-4;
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
  const unsigned n    = 5;
  const double a      = 1e-4;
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
  for (const double shift : { 1e-18, 1e-10 })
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
  nuclei.box          = Box{ 1e-3, 1e-3 };
  nuclei.positions    = { Point(1e-4, 1e-4), Point(5e-4, 5e-4), Point(1e-4, 1e-4) };
  nuclei.orientations = { 0, 0, 0 };
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
    EXPECT_NE(message_of<InputError>([&] { tessellate(nuclei, kind); })
                  .find("nuclei 0 and 2 coincide at (0.0001, 0.0001) m"),
              std::string::npos);
}

TEST(Degenerate, PeriodicImagesThatCoincideAreDuplicates)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 1e-3, 1e-3 };
  nuclei.positions    = { Point(0, 3e-4), Point(1e-3, 3e-4), Point(5e-4, 5e-4) };
  nuclei.orientations = { 0, 0, 0 };
  EXPECT_NE(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::periodic); })
                .find("nuclei 0 and 1 coincide"),
            std::string::npos);
}

TEST(Degenerate, NucleusOutsideTheBoxIsNamed)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 1e-3, 1e-3 };
  nuclei.positions    = { Point(1e-4, 1e-4), Point(5e-4, 1.5e-3) };
  nuclei.orientations = { 0, 0 };
  EXPECT_EQ(
      message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
      "nuclei: nucleus 1 at (0.0005, 0.0015) m lies outside the box [0, 0.001] x [0, 0.001] m.");
}

TEST(Degenerate, NucleusOnACorner)
{
  Nuclei nuclei;
  nuclei.box       = Box{ 1e-4, 1e-4 };
  nuclei.positions = {
    Point(0, 0), Point(0.6e-4, 0.3e-4), Point(0.3e-4, 0.8e-4), Point(1e-4, 1e-4)
  };
  nuclei.orientations = { 0, 0, 0, 0 };
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  expect_valid_geometry(topology);
  expect_sides_covered(topology);
  EXPECT_EQ(euler_characteristic(topology), 2);
}

TEST(Degenerate, EmptyNucleiAndBadBox)
{
  Nuclei nuclei;
  nuclei.box = Box{ 1e-3, 1e-3 };
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
            "nuclei: no nuclei; an RVE needs at least 1 grain.");
  nuclei.box          = Box{ 0, 1e-3 };
  nuclei.positions    = { Point(0, 0) };
  nuclei.orientations = { 0 };
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); }),
            "nuclei: Box width = 0 m and Box height = 0.001 m: both must be positive lengths.");
}

TEST(Degenerate, ZeroEdgeToleranceKeepsLatticesExact)
{
  // With no contraction, co-circularity comes from the exact predicate
  // alone, and vertices on the sides (reached through rounded mirrors across
  // the right and top sides) must still be shared.
  TessellationOptions exact;
  exact.edge_tolerance = 0;
  {
    const unsigned n    = 7;
    const auto topology = tessellate(square_lattice(n, 1. / 3, true), BoundaryKind::box, exact);
    expect_valid_geometry(topology);
    expect_sides_covered(topology);
    EXPECT_EQ(euler_characteristic(topology), 2);
    EXPECT_EQ(topology.n_channels(), 2 * (n + 1) * n);
  }
  {
    const auto topology =
        tessellate(hexagonal_lattice(4, 4, 3.3e-5, false), BoundaryKind::box, exact);
    expect_valid_geometry(topology);
    expect_sides_covered(topology);
    EXPECT_EQ(euler_characteristic(topology), 2);
  }
  {
    const unsigned n    = 7;
    const auto topology = tessellate(square_lattice(n, 1e-4, false), BoundaryKind::periodic, exact);
    expect_valid_geometry(topology);
    EXPECT_EQ(euler_characteristic(topology), 0);
    EXPECT_EQ(topology.n_vertices(), n * n);
    EXPECT_EQ(topology.n_channels(), 2 * n * n);
  }
}

TEST(Degenerate, PeriodicContractionKeepsOneVertexPosition)
{
  // A large edge tolerance merges many corners of a Poisson RVE; the cells
  // must still tile the torus exactly, sharing each merged vertex.
  RandomNucleiParameters p;
  p.n_grains           = 2000;
  p.seed               = 3;
  p.minimum_separation = 0;
  TessellationOptions coarse;
  coarse.edge_tolerance = 0.009;
  const auto topology   = tessellate(generate_random_nuclei(p), BoundaryKind::periodic, coarse);
  // Contracted edges are no longer exact bisectors, so H L / 2 no longer
  // tiles exactly; the cells themselves must.
  EXPECT_NEAR(total_cell_area(topology) / topology.box.area(), 1., 1e-12);
  expect_corners_at_vertices(topology);
  EXPECT_EQ(euler_characteristic(topology), 0);
  EXPECT_LT(topology.n_vertices(), 2u * 2000); // some corners did merge
}

TEST(Degenerate, NearlyCoincidentNucleiAreAnInputError)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 1, 1 };
  nuclei.positions    = { Point(0.75, 0.5), Point(std::nextafter(0.75, 1.), 0.5), Point(0.2, 0.3) };
  nuclei.orientations = { 0, 0, 0 };
  EXPECT_NE(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::box); })
                .find("nuclei 0 and 1 are 1.110223025e-16 m apart, within the rounding tolerance"),
            std::string::npos);
}

TEST(Degenerate, CornerNucleusHasAQuarterCell)
{
  // Four nuclei on the corners of a square box: each owns the quarter of
  // the box nearest to it.
  Nuclei nuclei;
  nuclei.box          = Box{ 2e-4, 2e-4 };
  nuclei.positions    = { Point(0, 0), Point(2e-4, 0), Point(0, 2e-4), Point(2e-4, 2e-4) };
  nuclei.orientations = { 0, 0, 0, 0 };
  const auto topology = tessellate(nuclei, BoundaryKind::box);
  expect_valid_geometry(topology);
  for (unsigned g = 0; g < 4; ++g)
    EXPECT_NEAR(cell_area(topology, g), 1e-8, 1e-20);
  // The centre of the box is a vertex of all four grains.
  unsigned n_four = 0;
  for (const auto &v : topology.vertices)
    n_four += v.n_grains == 4;
  EXPECT_EQ(n_four, 1u);
}

TEST(Degenerate, EdgeToleranceOutOfRange)
{
  TessellationOptions bad;
  bad.edge_tolerance = 0.02;
  EXPECT_EQ(message_of<InputError>(
                [&] { tessellate(square_lattice(3, 1e-4, false), BoundaryKind::box, bad); }),
            "Edge tolerance = 0.02: it must lie in [0, 0.01] (fraction of the nucleus spacing).");
}

TEST(Degenerate, LengthsOutsideDoublePrecisionRange)
{
  RandomNucleiParameters p;
  p.mean_grain_diameter = 1e300;
  EXPECT_NE(message_of<InputError>([&] { generate_random_nuclei(p); })
                .find("outside [1e-9, 1] m, the lengths the tessellation resolves"),
            std::string::npos);
}
