// Corner rounding (docs/theory.md section 8): the solid a Gibbs-Thomson arc
// removes, closed contours, the solid fraction, the r_c rule, a hexagonal
// closed form and the pipe radius that reaches the channel element.

#include <micro/base/exceptions.h>
#include <micro/channel/channel_element.h>
#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/network_system.h>
#include <micro/solid/solid_state.h>
#include <micro/solidification/corner_rounding.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "lattices.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  /** Shoelace area of a closed polygon (counter-clockwise positive). */
  double
  polygon_area(const std::vector<Point> &p)
  {
    double a = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
    {
      const Point &u = p[k], &v = p[(k + 1) % p.size()];
      a += 0.5 * (u.x() * v.y() - u.y() * v.x());
    }
    return a;
  }

  /** Every vertex at corner radius @p r. */
  SolidState
  with_corner_radius(SolidState state, const Topology &topology, const double r)
  {
    state.corner_radius.assign(topology.n_vertices(), r);
    return state;
  }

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

  /** Whether grain @p g is grain a of the channel behind its edge @p k. */
  bool
  is_grain_a(const Topology &topology, const unsigned g, const std::size_t k)
  {
    const Grain &grain = topology.grains[g];
    const Channel &c   = topology.channels[grain.edges[k].index];
    return c.grains[0] != c.grains[1]
               ? c.grains[0] == g
               : (grain.corners[k] - c.end_points[0]).norm() < 1e-9 * c.length;
  }

  /** sum_k L_k n_k over the faces of grain @p g (outward normals), from @p channel extents. */
  Point
  face_sum(const Topology &topology,
           const std::vector<std::array<FaceExtent, 2>> &channel,
           const std::vector<double> &boundary_length,
           const unsigned g)
  {
    const Grain &grain = topology.grains[g];
    Point sum          = Point::Zero();
    for (std::size_t k = 0; k < grain.edges.size(); ++k)
    {
      const auto &e = grain.edges[k];
      if (e.is_boundary)
      {
        sum += boundary_length[e.index] * outward_normal(topology.boundary_faces[e.index].side);
        continue;
      }
      const Channel &c = topology.channels[e.index];
      sum += is_grain_a(topology, g, k) ? channel[e.index][0].length() * c.normal
                                        : -channel[e.index][1].length() * c.normal;
    }
    return sum;
  }

  /** The outward normal integrated along an arc, by the (corrected) midpoint rule over 2000 pieces.
   */
  Point
  arc_normal_integral(const RoundedCorner &corner)
  {
    const Point from  = corner.start - corner.centre;
    const double turn = M_PI - corner.angle;
    const unsigned n  = 2000;
    const double phi0 = std::atan2(from.y(), from.x());
    const double step = turn / n;
    Point sum         = Point::Zero();
    for (unsigned k = 0; k < n; ++k)
    {
      const double a = phi0 + step * (k + 0.5);
      sum += corner.radius * step * Point(std::cos(a), std::sin(a));
    }
    // The midpoint rule integrates cos and sin exactly up to this factor.
    return step > 0 ? Point(sum * (std::sin(0.5 * step) / (0.5 * step))) : sum;
  }
} // namespace

TEST(CornerRounding, RemovedAreaMatchesTheNumericalAreaBetweenCornerAndArc)
{
  // A corner of interior angle theta at the origin, faces along t1 (into
  // the corner) and t2 (out of it); the region between the corner and the
  // arc tangent to both, sampled finely, by the shoelace formula.
  const double r = 2e-6;
  for (const double degrees : { 20., 45., 60., 90., 108., 120., 150., 175. })
  {
    const double theta = degrees * M_PI / 180;
    const double d     = r / std::tan(theta / 2);
    const Point t1(1, 0);
    const Point t2(std::cos(M_PI - theta), std::sin(M_PI - theta));
    const Point start = -d * t1, end = d * t2;
    const Point centre = start + r * Point(0, 1);
    std::vector<Point> region{ Point::Zero(), end };
    // Back along the arc from end to start (clockwise seen from the centre).
    const unsigned n  = 200000;
    const Point from  = end - centre;
    const double turn = M_PI - theta;
    for (unsigned k = 1; k < n; ++k)
    {
      const double a = -turn * k / n;
      region.push_back(centre + Point(std::cos(a) * from.x() - std::sin(a) * from.y(),
                                      std::sin(a) * from.x() + std::cos(a) * from.y()));
    }
    region.push_back(start);
    const double numerical = std::abs(polygon_area(region));
    EXPECT_NEAR(rounded_corner_area(r, theta), numerical, 1e-7 * numerical) << theta;
    // The spec's form r^2 [cot(theta/2) - (pi - theta)/2].
    EXPECT_NEAR(rounded_corner_area(r, theta),
                r * r * (1 / std::tan(theta / 2) - (M_PI - theta) / 2),
                1e-25);
  }
  // A straight "corner" removes nothing; a sharp one much.
  EXPECT_NEAR(rounded_corner_area(1, M_PI - 1e-9), 0, 1e-12);
  EXPECT_GT(rounded_corner_area(1, 0.1), 18);
}

TEST(CornerRounding, ContoursStillClose)
{
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    RandomNucleiParameters p;
    p.n_grains          = 200;
    p.seed              = 4;
    const auto topology = tessellate(generate_random_nuclei(p), kind);
    // Large radii, different per vertex (some arcs capped by short faces).
    SolidState state = random_solid(topology, 0.85, 0.95, 7);
    std::mt19937 random(3);
    std::uniform_real_distribution<double> radius(0.2e-6, 3e-6);
    state.corner_radius.resize(topology.n_vertices());
    for (double &r : state.corner_radius)
      r = radius(random);
    const SolidFaces faces = solid_faces(topology, state);
    ASSERT_EQ(faces.film.size(), topology.n_channels());
    unsigned n_rounded = 0, n_inner = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      // The faces the mechanics' forces use close: the arcs' pressure is
      // carried by the sharp lever lengths.
      EXPECT_LT(face_sum(topology, faces.channel, faces.boundary_length, g).norm(), 1e-12 * 1e-4)
          << g;
      const auto corners = rounded_corners(topology, state, g);
      Point arcs         = Point::Zero();
      for (const RoundedCorner &c : corners)
      {
        arcs += arc_normal_integral(c);
        n_rounded += c.radius > 0;
        EXPECT_NEAR((c.start - c.centre).norm(), c.radius, 1e-9 * c.radius + 1e-20);
        EXPECT_NEAR((c.end - c.centre).norm(), c.radius, 1e-9 * c.radius + 1e-20);
        EXPECT_NEAR(
            (c.end - c.start).norm(), 2 * c.cut * std::sin(c.angle / 2), 1e-9 * c.cut + 1e-20);
      }
      // The rounded contour closes: the flat parts (the films) plus the
      // arcs, for grains with channels only (boundary faces keep no film).
      const Grain &grain = topology.grains[g];
      bool inner         = true;
      for (const auto &e : grain.edges)
        inner = inner && !e.is_boundary;
      if (!inner)
        continue;
      ++n_inner;
      const Point flat = face_sum(topology, faces.film, faces.boundary_length, g);
      EXPECT_GT(flat.norm(), 1e-3 * arcs.norm()) << "the films alone do not close";
      EXPECT_LT((flat + arcs).norm(), 1e-9 * 1e-4) << "grain " << g;
    }
    EXPECT_GT(n_inner, 100u);
    EXPECT_GT(n_rounded, 5 * topology.n_grains());
  }
}

TEST(CornerRounding, ArcsCappedByTheFaces)
{
  // An infinite r_c (at the liquidus): every arc takes half of the shorter
  // face at its corner, no film gets a negative length, contours close.
  const auto topology    = random_box_rve(100, 6);
  const SolidState state = with_corner_radius(
      random_solid(topology, 0.8, 0.95, 2), topology, std::numeric_limits<double>::infinity());
  const SolidFaces faces = solid_faces(topology, state);
  unsigned n_empty       = 0;
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    for (unsigned side = 0; side < 2; ++side)
    {
      EXPECT_GE(faces.film[c][side].length(), -1e-12 * 1e-4);
      EXPECT_LE(faces.film[c][side].length(), faces.channel[c][side].length());
      EXPECT_GE(faces.film[c][side].begin, faces.channel[c][side].begin - 1e-12 * 1e-4);
      n_empty += faces.film[c][side].length() < 1e-12 * 1e-4;
    }
  EXPECT_GT(n_empty, 0u) << "faces shorter than both neighbours lose all their film";
  for (unsigned g = 0; g < topology.n_grains(); ++g)
  {
    EXPECT_LT(face_sum(topology, faces.channel, faces.boundary_length, g).norm(), 1e-12 * 1e-4)
        << g;
    for (const RoundedCorner &c : rounded_corners(topology, state, g))
    {
      EXPECT_TRUE(std::isfinite(c.radius));
      EXPECT_GT(c.radius, 0);
      EXPECT_TRUE(std::isfinite(c.area));
    }
  }
  EXPECT_LT(solid_fraction(topology, state),
            solid_fraction(topology, random_solid(topology, 0.8, 0.95, 2)));
}

TEST(CornerRounding, HexagonalFilmsAndSolidClosedForm)
{
  // Regular hexagons, uniform g and r (no cap): every corner at an inner
  // vertex is 120 degrees, so each face loses r cot(60) = r / sqrt(3) at
  // such an end, and a whole hexagon loses 6 r^2 (1/sqrt 3 - pi/6) of solid.
  const double s = 100e-6, r = 1.5e-6;
  const auto topology = tessellate(hexagonal_lattice(6, 6, s, false), BoundaryKind::box);
  const double corner = r * r * (1 / std::sqrt(3.) - M_PI / 6);
  for (const double g : { 0.9, 0.95, 0.98 })
  {
    const SolidState state = with_corner_radius(uniform_solid_state(topology, g), topology, r);
    const SolidFaces faces = solid_faces(topology, state);
    unsigned n_inner       = 0;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const Channel &ch = topology.channels[c];
      if (topology.vertices[ch.vertices[0]].sides || topology.vertices[ch.vertices[1]].sides)
        continue;
      ++n_inner;
      for (unsigned side = 0; side < 2; ++side)
      {
        const double L = interface_length(ch.length, g);
        EXPECT_NEAR(faces.channel[c][side].length(), L, 1e-12 * s);
        EXPECT_NEAR(faces.film[c][side].length(), L - 2 * r / std::sqrt(3.), 1e-12 * s);
        EXPECT_NEAR(
            faces.film[c][side].begin, faces.channel[c][side].begin + r / std::sqrt(3.), 1e-12 * s);
      }
    }
    EXPECT_GT(n_inner, 50u);
    unsigned n_hexagons = 0;
    double removed      = 0;
    for (unsigned k = 0; k < topology.n_grains(); ++k)
    {
      const auto corners = rounded_corners(topology, state, k);
      for (const RoundedCorner &c : corners)
        removed += c.area;
      if (topology.grains[k].edges.size() != 6 || corners.size() != 6)
        continue;
      bool inner = true;
      for (const auto &e : topology.grains[k].edges)
        inner = inner && !e.is_boundary;
      if (!inner)
        continue;
      ++n_hexagons;
      double area = 0;
      for (const RoundedCorner &c : corners)
      {
        EXPECT_NEAR(c.angle, 2 * M_PI / 3, 1e-12);
        EXPECT_NEAR(c.radius, r, 1e-12 * r);
        EXPECT_NEAR(c.cut, r / std::sqrt(3.), 1e-12 * r);
        area += c.area;
      }
      EXPECT_NEAR(area, 6 * corner, 1e-9 * corner);
    }
    EXPECT_GT(n_hexagons, 10u);
    EXPECT_NEAR(solid_fraction(topology, state), g - removed / topology.box.area(), 1e-12);
  }
}

TEST(CornerRounding, SolidFractionIsTheTrianglesLessTheCorners)
{
  for (const auto kind : { BoundaryKind::box, BoundaryKind::periodic })
  {
    RandomNucleiParameters p;
    p.n_grains             = 200;
    p.seed                 = 5;
    const auto topology    = tessellate(generate_random_nuclei(p), kind);
    const SolidState sharp = random_solid(topology, 0.85, 0.97, 11);
    const double triangles = solid_fraction(topology, sharp);
    for (const double r : { 1e-8, 1e-6, 4e-6 })
    {
      const SolidState round = with_corner_radius(sharp, topology, r);
      double corners = 0, outline = 0, polygons = 0;
      for (unsigned g = 0; g < topology.n_grains(); ++g)
      {
        const auto list = rounded_corners(topology, round, g);
        for (const RoundedCorner &c : list)
        {
          corners += c.area;
          // The outline inscribes each arc in pieces of equal angle: add
          // back the circular segments it cuts off.
          const double turn = M_PI - c.angle;
          const unsigned n  = std::max(1u, static_cast<unsigned>(std::ceil(turn / (M_PI / 36))));
          if (c.radius > 0)
            outline += n * 0.5 * c.radius * c.radius * (turn / n - std::sin(turn / n));
        }
        outline += polygon_area(solid_polygon(topology, round, g));
        polygons += polygon_area(solid_polygon(topology, sharp, g));
      }
      const double A = topology.box.area();
      EXPECT_NEAR(solid_fraction(topology, round), triangles - corners / A, 1e-12);
      EXPECT_LT(solid_fraction(topology, round), triangles);
      // Independent geometry: the area inside the rounded outline.
      EXPECT_NEAR((polygons - outline) / A, corners / A, 1e-6 * corners / A + 1e-15) << r;
    }
  }
}

TEST(CornerRounding, GibbsThomsonRadiusShrinksAsTheTemperatureFalls)
{
  const AlloyParameters alloy;
  const double T_L = liquidus_temperature(alloy);
  EXPECT_TRUE(std::isinf(gibbs_thomson_corner_radius(alloy, T_L)));
  EXPECT_TRUE(std::isinf(gibbs_thomson_corner_radius(alloy, T_L + 5)));
  double previous = std::numeric_limits<double>::infinity();
  for (double T = T_L - 0.01; T > alloy.eutectic_temperature; T -= 0.37)
  {
    const double r = gibbs_thomson_corner_radius(alloy, T);
    EXPECT_LT(r, previous) << T;
    EXPECT_NEAR(r, alloy.gibbs_thomson_coefficient / (T_L - T), 1e-15 * r);
    previous = r;
  }
  // 10 K below the liquidus: 24 nm.
  EXPECT_NEAR(gibbs_thomson_corner_radius(alloy, T_L - 10), 2.4e-8, 1e-20);
}

TEST(CornerRounding, CooledRveRoundsItsCornersAndKeepsTheSolidFraction)
{
  const Topology topology = random_box_rve(60, 2);
  RveSolidificationParameters parameters;
  parameters.model           = SolidificationModel::scheil;
  parameters.corners.enabled = true;
  RveSolidification rounded(topology, parameters);
  parameters.corners.enabled = false;
  RveSolidification sharp(topology, parameters);
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 60; ++step)
  {
    const double T = rounded.temperature() - 1;
    rounded.advance(T, 1);
    sharp.advance(T, 1);
    const SolidState &state = rounded.solid_state();
    ASSERT_EQ(state.corner_radius.size(), topology.n_vertices());
    EXPECT_NEAR(state.corner_radius[0], gibbs_thomson_corner_radius(parameters.alloy, T), 1e-20);
    EXPECT_LT(state.corner_radius[0], previous);
    previous = state.corner_radius[0];
    EXPECT_EQ(state.channel_solid_fraction, sharp.solid_state().channel_solid_fraction);
    double corners = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      for (const RoundedCorner &c : rounded_corners(topology, state, g))
        corners += c.area;
    EXPECT_GT(corners, 0);
    EXPECT_NEAR(
        rounded.solid_fraction(), sharp.solid_fraction() - corners / topology.box.area(), 1e-13);
    EXPECT_LT(rounded.solid_fraction(), sharp.solid_fraction());
  }
  // The cooling stops at the target of the rounded solid fraction.
  parameters.corners.enabled = true;
  RveSolidification cooled(topology, parameters);
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.9;
  const CoolingResult result    = cool_to_solid_fraction(cooled, cooling);
  EXPECT_TRUE(result.reached);
  EXPECT_NEAR(cooled.solid_fraction(), 0.9, 1e-6);
  EXPECT_NEAR(result.history.back().solid_fraction, cooled.solid_fraction(), 1e-15);
}

TEST(CornerRounding, PipeRadiusFromCornersNeedsRounding)
{
  const Topology topology = random_box_rve(20, 1);
  RveSolidificationParameters parameters;
  parameters.corners.pipe_radius_from_corners = true;
  EXPECT_EQ(message_of<InputError>([&] { RveSolidification rve(topology, parameters); }),
            "Material/Pipe radius = auto takes the pipe radius from the rounded corners: it needs "
            "Solidification/Corner rounding = true (or give Material/Pipe radius in m).");
  parameters.corners.enabled = true;
  RveSolidification rve(topology, parameters);
  rve.advance(rve.temperature() - 20, 20);
  const SolidFaces faces = solid_faces(topology, rve.solid_state());
  ASSERT_EQ(faces.pipe_radius.size(), topology.n_channels());
  // 20 K below the liquidus r_c = 12 nm; no face is short enough to cap it... almost:
  unsigned n_at_r_c = 0;
  for (const double r_p : faces.pipe_radius)
  {
    EXPECT_LE(r_p, 1.2e-8 * (1 + 1e-12));
    EXPECT_GT(r_p, 0);
    n_at_r_c += std::abs(r_p - 1.2e-8) < 1e-12 * 1.2e-8;
  }
  EXPECT_GT(n_at_r_c, topology.n_channels() / 2);
}

TEST(CornerRounding, PipeRadiusReachesTheChannelElement)
{
  // Periodic square lattice: every corner is 90 degrees (four grains per
  // vertex), every face loses r cot(45) = r at both ends.
  const double a = 100e-6, g = 0.92, r = 1.5e-6;
  const auto topology = tessellate(square_lattice(6, a, false), BoundaryKind::periodic);
  SolidState state    = with_corner_radius(uniform_solid_state(topology, g), topology, r);
  state.pipe_radius_from_corners = true;
  const SolidFaces faces         = solid_faces(topology, state);
  ChannelMaterial material;
  material.pipe_radius = 7e-6; // replaced per channel
  for (unsigned c = 0; c < topology.n_channels(); ++c)
  {
    EXPECT_NEAR(faces.pipe_radius[c], r, 1e-12 * r);
    const ChannelMaterial m = channel_material(material, faces, c);
    EXPECT_EQ(m.pipe_radius, faces.pipe_radius[c]);
    EXPECT_EQ(m.viscosity, material.viscosity);
    const ChannelOverlap film =
        film_overlap(faces, c, 0, channel_overlap(faces.channel[c][0], faces.channel[c][1], 0));
    const double h      = half_width(topology.channels[c].height, g);
    const double L_film = interface_length(topology.channels[c].length, g) - 2 * r;
    EXPECT_NEAR(film.L_c, L_film, 1e-12 * a);
    const ChannelCoefficients k = channel_coefficients(h, film, m);
    const double mu             = material.viscosity;
    EXPECT_NEAR(k.C1,
                2 * h * h * h / (3 * mu * L_film) +
                    M_PI * std::pow(r, 4) / (8 * mu * material.mean_grain_diameter * L_film),
                1e-10 * k.C1);
  }
  // Without the flag the explicit radius stays.
  state.pipe_radius_from_corners  = false;
  const SolidFaces explicit_faces = solid_faces(topology, state);
  EXPECT_TRUE(explicit_faces.pipe_radius.empty());
  EXPECT_EQ(channel_material(material, explicit_faces, 0).pipe_radius, 7e-6);
  // Sharp corners: the film is the face overlap itself.
  const SolidFaces sharp = solid_faces(topology, uniform_solid_state(topology, g));
  EXPECT_TRUE(sharp.film.empty());
  const ChannelOverlap o = channel_overlap(sharp.channel[0][0], sharp.channel[0][1], 1e-6);
  EXPECT_EQ(film_overlap(sharp, 0, 1e-6, o).L_c, o.L_c);
}

TEST(CornerRounding, SquareArrayPermeabilityWithRoundedCornersAndPipes)
{
  // Periodic square array, gradient along x: only the films along x carry
  // flow, each with C1 = 2h^3/(3 mu L') + pi r_p^4/(8 mu D_av L'), L' = a sqrt(g)
  // - 2r, and the linear pressure field is exact: K = mu C1.
  const double a = 100e-6, r = 4e-6;
  const auto topology = tessellate(square_lattice(6, a, false), BoundaryKind::periodic);
  MechanicsParameters mechanics;
  const double D_av = mechanics.material.mean_grain_diameter;
  for (const double g : { 0.9, 0.95 })
  {
    const double h   = half_width(a / 2, g);
    const double L   = interface_length(a, g);
    const double L_f = L - 2 * r;
    const PermeabilityResult plain =
        compute_permeability(topology, uniform_solid_state(topology, g), mechanics);
    const double K_sharp = 2 * h * h * h / (3 * L);
    ASSERT_NEAR(plain.K(0, 0), K_sharp, 1e-8 * K_sharp) << "square array without rounding";
    SolidState state = with_corner_radius(uniform_solid_state(topology, g), topology, r);
    const PermeabilityResult films = compute_permeability(topology, state, mechanics);
    const double K_films           = 2 * h * h * h / (3 * L_f);
    EXPECT_NEAR(films.K(0, 0), K_films, 1e-8 * K_films) << g;
    EXPECT_NEAR(films.K(1, 1), K_films, 1e-8 * K_films) << g;
    state.pipe_radius_from_corners = true;
    const PermeabilityResult pipes = compute_permeability(topology, state, mechanics);
    const double K_pipes           = K_films + M_PI * std::pow(r, 4) / (8 * D_av * L_f);
    EXPECT_GT(K_pipes, 1.01 * K_films);
    EXPECT_NEAR(pipes.K(0, 0), K_pipes, 1e-8 * K_pipes) << g;
    EXPECT_NEAR(pipes.K(1, 1), K_pipes, 1e-8 * K_pipes) << g;
  }
}

TEST(CornerRounding, TerzaghiHoldsWithRoundedCornersAndPipes)
{
  // The sharp lever lengths carry the arcs' pressure, so a uniform pressure
  // still pushes no grain; the balances hold with the shortened films and
  // per-channel pipes.
  const Topology topology = random_box_rve(200, 3);
  SolidState solid        = random_solid(topology, 0.88, 0.96, 5);
  std::mt19937 random(9);
  std::uniform_real_distribution<double> radius(0.5e-6, 2e-6);
  solid.corner_radius.resize(topology.n_vertices());
  for (double &r : solid.corner_radius)
    r = radius(random);
  solid.pipe_radius_from_corners = true;
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkState state = reference_state(topology);
  for (const bool feeding : { true, false })
  {
    TensionParameters t;
    t.ideal_feeding             = feeding;
    t.pressure                  = 0;
    const NetworkSolution a     = system.solve(state, tension_conditions(topology.box, t));
    t.pressure                  = 1e5;
    BoundaryConditions absolute = tension_conditions(topology.box, t);
    absolute.reference_pressure = 0;
    const NetworkSolution b     = system.solve(state, absolute);
    double difference = 0, size = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      difference = std::max(difference, (a.grain_velocity[g] - b.grain_velocity[g]).norm());
      size       = std::max(size, a.grain_velocity[g].norm());
    }
    EXPECT_LT(difference / size, 1e-5) << "feeding " << feeding;
    EXPECT_LT(a.force_imbalance, 1e-10);
    EXPECT_LT(a.mass_imbalance, 1e-10);
  }
}
