#include <micro/base/exceptions.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  Topology
  random_rve(const BoundaryKind kind, const std::uint64_t seed = 4)
  {
    RandomNucleiParameters p;
    p.n_grains = 200;
    p.seed     = seed;
    return tessellate(generate_random_nuclei(p), kind);
  }
} // namespace

TEST(SolidState, UniformSolidFractionIsTheRveSolidFraction)
{
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    const auto topology = random_rve(kind);
    for (const double g : { 0.5, 0.92, 0.975, 1.0 })
      EXPECT_NEAR(solid_fraction(topology, uniform_solid_state(topology, g)) / g, 1., 1e-12);
  }
}

TEST(SolidState, NonUniformSolidFractionByHand)
{
  // 2 x 2 square lattice of spacing a: 4 channels (8 triangles) and 8
  // boundary faces (8 triangles), every triangle of area a^2 / 4. With g =
  // 0.9 on the channels and 0.8 on the faces, g_s = (8 0.9 + 8 0.8) / 16.
  const auto topology = tessellate(square_lattice(2, 1e-4, false), BoundaryKind::box);
  ASSERT_EQ(topology.n_channels(), 4u);
  ASSERT_EQ(topology.n_boundary_faces(), 8u);
  SolidState state = uniform_solid_state(topology, 0.9);
  for (auto &g : state.face_solid_fraction)
    g = 0.8;
  EXPECT_NEAR(solid_fraction(topology, state), 0.85, 1e-15);
}

TEST(SolidState, FilmHalfWidthAndInterfaceLength)
{
  EXPECT_DOUBLE_EQ(half_width(50e-6, 0.81), 50e-6 * 0.1);
  EXPECT_DOUBLE_EQ(interface_length(30e-6, 0.81), 30e-6 * 0.9);
  // Regular hexagon: 2h / L = sqrt(3) (1 - sqrt g) / sqrt g.
  const double s = 1e-4, g = 0.92;
  const auto topology = tessellate(hexagonal_lattice(6, 6, s, false), BoundaryKind::box);
  for (const auto &c : topology.channels)
    if (!topology.vertices[c.vertices[0]].sides && !topology.vertices[c.vertices[1]].sides)
      {
        EXPECT_NEAR(2 * half_width(c.height, g) / interface_length(c.length, g),
                    std::sqrt(3.) * (1 - std::sqrt(g)) / std::sqrt(g),
                    1e-12);
      }
}

TEST(SolidState, UniformSolidIsTheCellScaledAboutItsNucleus)
{
  const auto topology = random_rve(BoundaryKind::box);
  const double g      = 0.9;
  const auto state    = uniform_solid_state(topology, g);
  for (unsigned k = 0; k < topology.n_grains(); ++k)
  {
    const auto &grain = topology.grains[k];
    const auto solid  = solid_polygon(topology, state, k);
    ASSERT_EQ(solid.size(), grain.corners.size());
    for (std::size_t j = 0; j < solid.size(); ++j)
    {
      const Point expected = grain.nucleus + std::sqrt(g) * (grain.corners[j] - grain.nucleus);
      ASSERT_NEAR((solid[j] - expected).norm(), 0., 1e-9 * std::sqrt(topology.box.area() / 200));
    }
  }
}

TEST(SolidState, NonUniformSolidFacesLieAtTheirOwnOffsets)
{
  // Each solid face lies at sqrt(g_k) H_k from its nucleus, so the face
  // lengths used by the mechanics close every grain's contour. Hexagonal
  // cells keep all faces at these (moderate) differences in g.
  const auto topology = tessellate(hexagonal_lattice(8, 8, 1e-4, false), BoundaryKind::box);
  SolidState state    = uniform_solid_state(topology, 0.9);
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    state.channel_solid_fraction[c] = 0.88 + 0.05 * ((c * 7919) % 11) / 10.;
  for (unsigned k = 0; k < topology.n_grains(); ++k)
  {
    const auto &grain = topology.grains[k];
    const auto solid  = solid_polygon(topology, state, k);
    ASSERT_EQ(solid.size(), grain.corners.size());
    for (std::size_t j = 0; j < solid.size(); ++j)
    {
      const auto &edge    = grain.edges[j];
      const double g      = edge.is_boundary ? state.face_solid_fraction[edge.index]
                                             : state.channel_solid_fraction[edge.index];
      const double height = edge.is_boundary ? topology.boundary_faces[edge.index].height
                                             : topology.channels[edge.index].height;
      const Point d       = solid[(j + 1) % solid.size()] - solid[j];
      const Point cell_d  = grain.corners[(j + 1) % solid.size()] - grain.corners[j];
      // Faces stay parallel to the cell edges, pointing the same way.
      ASSERT_GT(d.normalized().dot(cell_d.normalized()), 1 - 1e-12) << k << " " << j;
      const Point n(d.y(), -d.x());
      ASSERT_NEAR(
          n.normalized().dot(solid[j] - grain.nucleus), std::sqrt(g) * height, 1e-12 * 1e-4);
    }
  }
}

TEST(SolidState, SolidFractionOutsideRangeIsAnError)
{
  const auto topology = random_rve(BoundaryKind::box);
  EXPECT_EQ(message_of<InputError>([&] { uniform_solid_state(topology, 1.2); }),
            "Solid fraction = 1.2: it must lie in (0, 1].");
  EXPECT_EQ(message_of<InputError>([&] { uniform_solid_state(topology, 0); }),
            "Solid fraction = 0: it must lie in (0, 1].");
}
