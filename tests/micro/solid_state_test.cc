#include <micro/base/exceptions.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <random>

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

namespace
{
  /** Solid fractions drawn per channel and face in [lo, hi]. */
  SolidState
  random_solid(const Topology &topology, const double lo, const double hi, const unsigned seed)
  {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> g(lo, hi);
    SolidState s = uniform_solid_state(topology, 0.5);
    for (double &x : s.channel_solid_fraction)
      x = g(random);
    for (double &x : s.face_solid_fraction)
      x = g(random);
    return s;
  }

  /** sum_k L_k n_k over the solid faces of grain @p g (outward normals). */
  Point
  contour_sum(const Topology &topology, const SolidFaces &faces, const unsigned g)
  {
    const Grain &grain = topology.grains[g];
    Point sum          = Point::Zero();
    for (std::size_t k = 0; k < grain.edges.size(); ++k)
    {
      const auto &e = grain.edges[k];
      if (e.is_boundary)
      {
        sum += faces.boundary_length[e.index] * outward_normal(topology.boundary_faces[e.index].side);
        continue;
      }
      const Channel &c = topology.channels[e.index];
      const bool is_a  = c.grains[0] != c.grains[1] ? c.grains[0] == g
                                                    : (grain.corners[k] - c.end_points[0]).norm() < 1e-9 * c.length;
      sum += is_a ? faces.channel[e.index][0].length() * c.normal : -faces.channel[e.index][1].length() * c.normal;
    }
    return sum;
  }
} // namespace

TEST(SolidState, UniformSolidFacesAreEqualCentredAndScaled)
{
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    const auto topology = random_rve(kind);
    const double g      = 0.9;
    const SolidFaces f  = solid_faces(topology, uniform_solid_state(topology, g));
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const double L = interface_length(topology.channels[c].length, g);
      EXPECT_NEAR(f.channel[c][0].length(), L, 1e-12 * topology.channels[c].length + 1e-18);
      EXPECT_NEAR(f.channel[c][0].begin, f.channel[c][1].begin, 1e-12 * topology.channels[c].length + 1e-18);
      EXPECT_NEAR(f.channel[c][0].end, f.channel[c][1].end, 1e-12 * topology.channels[c].length + 1e-18);
    }
    for (unsigned b = 0; b < topology.n_boundary_faces(); ++b)
      EXPECT_NEAR(f.boundary_length[b], interface_length(topology.boundary_faces[b].length, g), 1e-12 * 1e-4);
    // The general overlap of equal centred faces is the spec's.
    const ChannelOverlap general = channel_overlap(f.channel[0][0], f.channel[0][1], 1e-6);
    const ChannelOverlap spec    = channel_overlap(f.channel[0][0].length(), 1e-6);
    EXPECT_NEAR(general.L_c, spec.L_c, 1e-15);
    EXPECT_NEAR(general.L_ia, spec.L_ia, 1e-15);
    EXPECT_NEAR(general.L_ja, spec.L_ja, 1e-15);
    EXPECT_NEAR(general.L_ib, spec.L_ib, 1e-15);
    EXPECT_NEAR(general.L_jb, spec.L_jb, 1e-15);
  }
}

TEST(SolidState, NonUniformSolidContoursClose)
{
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    const auto topology = random_rve(kind);
    // Mild and strong contrasts (the latter makes short faces vanish).
    for (const auto &[lo, hi] : { std::pair{ 0.85, 0.95 }, std::pair{ 0.3, 0.999 } })
    {
      const SolidFaces f = solid_faces(topology, random_solid(topology, lo, hi, 7));
      unsigned vanished  = 0;
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        EXPECT_LT(contour_sum(topology, f, g).norm(), 1e-12 * 1e-4) << "grain " << g;
      for (const auto &c : f.channel)
        for (const auto &face : c)
        {
          EXPECT_GE(face.length(), 0);
          vanished += face.length() == 0;
        }
      if (lo < 0.5)
      {
        EXPECT_GT(vanished, 0u) << "strong contrast removes some faces";
      }
    }
  }
}

TEST(SolidState, FacesAtFullSolidAreNotSplit)
{
  // A face at g = 1 lies on its cell edge; clipping along that line can
  // leave it in collinear pieces. Each face must still be whole: the face
  // lengths add up to the solid polygons' perimeters.
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    const auto topology = random_rve(kind);
    SolidState state    = random_solid(topology, 0.85, 0.97, 3);
    for (unsigned c = 0; c < topology.n_channels(); c += 3)
      state.channel_solid_fraction[c] = 1;
    for (unsigned f = 0; f < topology.n_boundary_faces(); f += 2)
      state.face_solid_fraction[f] = 1;
    const SolidFaces faces = solid_faces(topology, state);
    double lengths = 0, perimeters = 0;
    for (const auto &c : faces.channel)
      lengths += c[0].length() + c[1].length();
    for (const double L : faces.boundary_length)
      lengths += L;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto polygon = solid_polygon(topology, state, g);
      for (std::size_t k = 0; k < polygon.size(); ++k)
        perimeters += (polygon[(k + 1) % polygon.size()] - polygon[k]).norm();
    }
    EXPECT_NEAR(lengths, perimeters, 1e-12 * perimeters);
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      EXPECT_LT(contour_sum(topology, faces, g).norm(), 1e-12 * 1e-4) << "grain " << g;
  }
}
