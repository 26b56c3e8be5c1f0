#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <map>

#include "lattices.h"
#include "network_checks.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  Nuclei
  random_nuclei(const unsigned n, const std::uint64_t seed)
  {
    RandomNucleiParameters p;
    p.n_grains = n;
    p.seed     = seed;
    return generate_random_nuclei(p);
  }
} // namespace

TEST(PeriodicTessellation, RandomRveTilesTheTorus)
{
  for (const std::uint64_t seed : { 1u, 2u })
  {
    const auto topology = tessellate(random_nuclei(200, seed), BoundaryKind::periodic);
    EXPECT_EQ(topology.n_grains(), 200u);
    EXPECT_EQ(topology.n_boundary_faces(), 0u);
    expect_valid_geometry(topology);
    EXPECT_EQ(euler_characteristic(topology), 0);
    // On a torus every Delaunay triangulation has 2N faces and 3N edges.
    EXPECT_EQ(topology.n_vertices(), 2 * topology.n_grains());
    EXPECT_EQ(topology.n_channels(), 3 * topology.n_grains());
    for (const auto &v : topology.vertices)
    {
      EXPECT_EQ(v.n_grains, 3u);
      EXPECT_TRUE(topology.box.contains(v.position));
    }
  }
}

TEST(PeriodicTessellation, InteriorCellsAgreeWithTheBoxTessellation)
{
  // Cells far from the sides do not know how the RVE is closed.
  const auto nuclei   = random_nuclei(400, 3);
  const auto box      = tessellate(nuclei, BoundaryKind::box);
  const auto periodic = tessellate(nuclei, BoundaryKind::periodic);
  const double margin = 2.5 * std::sqrt(nuclei.box.area() / nuclei.n_nuclei());
  unsigned compared   = 0;
  for (unsigned g = 0; g < nuclei.n_nuclei(); ++g)
  {
    const Point &p = nuclei.positions[g];
    bool far       = true;
    for (const Side s : all_sides)
      far = far && nuclei.box.distance_inside(p, s) > margin;
    if (!far)
      continue;
    ++compared;
    EXPECT_NEAR(cell_area(box, g), cell_area(periodic, g), 1e-12 * nuclei.box.area() / 400);
    EXPECT_EQ(box.grains[g].corners.size(), periodic.grains[g].corners.size());
  }
  EXPECT_GT(compared, 100u);
}

TEST(PeriodicTessellation, SquareLatticeHasFourGrainVertices)
{
  const double a      = 1e-4;
  const auto nuclei   = square_lattice(6, a, false);
  const auto topology = tessellate(nuclei, BoundaryKind::periodic);
  expect_valid_geometry(topology);
  EXPECT_EQ(euler_characteristic(topology), 0);
  EXPECT_EQ(topology.n_channels(), 2u * 36);
  EXPECT_EQ(topology.n_vertices(), 36u);
  for (const auto &v : topology.vertices)
    EXPECT_EQ(v.n_grains, 4u);
  for (const auto &c : topology.channels)
  {
    EXPECT_NEAR(c.length, a, 1e-12 * a);
    EXPECT_NEAR(c.height, a / 2, 1e-12 * a);
  }
}

TEST(PeriodicTessellation, NucleusOnTheRightSideIsItsLeftImage)
{
  auto nuclei             = random_nuclei(100, 9);
  nuclei.positions[0].x() = nuclei.box.width; // same point as x = 0 on the torus
  const auto topology     = tessellate(nuclei, BoundaryKind::periodic);
  expect_valid_geometry(topology);
  EXPECT_EQ(topology.grains[0].nucleus.x(), 0.);
}

TEST(PeriodicTessellation, TooFewNucleiForOneSheetIsAnError)
{
  Nuclei nuclei;
  nuclei.box          = Box{ 1e-4, 1e-4 };
  nuclei.positions    = { Point(0.2e-4, 0.3e-4), Point(0.7e-4, 0.6e-4) };
  nuclei.orientations = { 0., 0. };
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::periodic); }),
            "Boundary = periodic: the Delaunay triangulation of these 2 nuclei is not valid in "
            "one sheet of the periodic box (some empty circle is too large for the box: too few "
            "nuclei, or nuclei clustered); use more grains or Boundary = box.");
}

TEST(PeriodicTessellation, NonSquareBoxIsAnError)
{
  Nuclei nuclei = random_nuclei(50, 1);
  nuclei.box.width *= 1.5;
  EXPECT_EQ(message_of<InputError>([&] { tessellate(nuclei, BoundaryKind::periodic); }),
            "Boundary = periodic needs a square box (the periodic domain of CGAL's "
            "Periodic_2_Delaunay_triangulation_2): Box width = 0.000939985603 m, Box "
            "height = 0.0006266570687 m.");
}

TEST(PeriodicTessellation, SameSeedGivesIdenticalTopology)
{
  const auto a = tessellate(random_nuclei(300, 5), BoundaryKind::periodic);
  std::vector<std::vector<double>> clutter;
  for (unsigned k = 0; k < 200; ++k)
    clutter.emplace_back(17 + 13 * k, 1.);
  const auto b = tessellate(random_nuclei(300, 5), BoundaryKind::periodic);
  expect_identical_networks(a, b);
}

TEST(PeriodicTessellation, LatticeNucleiOnCgalDummyPoints)
{
  // CGAL seeds the periodic triangulation with 12 dummy points at
  // ((j/3 + i/6) L, i L/4); nuclei of a 12 x 12 lattice through the origin
  // land exactly on 11 of them and must take over their vertices.
  Nuclei nuclei = square_lattice(12, 1e-4, false);
  for (auto &p : nuclei.positions)
    p -= Point(0.5e-4, 0.5e-4); // nuclei at i a: on the dummy grid (i a = k L / 6 for even i)
  const auto topology = tessellate(nuclei, BoundaryKind::periodic);
  expect_valid_geometry(topology);
  EXPECT_EQ(topology.n_grains(), 144u);
  EXPECT_EQ(euler_characteristic(topology), 0);
}
