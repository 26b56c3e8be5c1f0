// Periodic RVEs under a macroscopic strain rate and liquid pressure
// (docs/theory.md section 11): linearity, tangent, Hill-Mandel, Terzaghi,
// mass balance, frame and image invariance.

#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/macro_load.h>
#include <micro/mechanics/step_engine.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>
#include <random>

using namespace hottear::micro;

namespace
{
  Topology
  periodic_rve(const unsigned n, const std::uint64_t seed)
  {
    RandomNucleiParameters p;
    p.n_grains = n;
    p.seed     = seed;
    return tessellate(generate_random_nuclei(p), BoundaryKind::periodic);
  }

  /** A deformed state: small random fluctuations and a macroscopic gradient. */
  NetworkState
  deformed_state(const Topology &topology, const double g, const std::uint64_t seed)
  {
    NetworkState state = reference_state(topology);
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    double h_min = INFINITY;
    for (const Channel &c : topology.channels)
      h_min = std::min(h_min, half_width(c.height, g));
    for (Point &d : state.displacement)
      d = 0.2 * h_min * Point(u(random), u(random));
    state.displacement_gradient << 2e-4, 1e-4, -0.5e-4, -1e-4;
    return state;
  }

  Eigen::Vector3d
  voigt(const Eigen::Matrix2d &s)
  {
    return Eigen::Vector3d(s(0, 0), s(1, 1), s(0, 1));
  }

  Eigen::Vector3d
  engineering(const Eigen::Matrix2d &D)
  {
    return Eigen::Vector3d(D(0, 0), D(1, 1), 2 * D(0, 1));
  }

  /** Moves grain @p g to its periodic image at +@p shift (the same RVE, another representative). */
  void
  move_to_image(Topology &topology, NetworkState &state, const unsigned g, const Point &shift)
  {
    Grain &grain = topology.grains[g];
    grain.nucleus += shift;
    grain.position += shift;
    for (Point &p : grain.corners)
      p += shift;
    for (Channel &c : topology.channels)
    {
      if (c.grains[0] == g)
      {
        for (Point &p : c.end_points)
          p += shift;
        c.offset += shift;
      }
      if (c.grains[1] == g)
        c.offset -= shift;
    }
    state.displacement[g] += state.displacement_gradient * shift;
  }

  const double g_solid = 0.9;
} // namespace

TEST(MacroLoad, RandomPeriodicTangentIsSymmetricPsdAndGivesTheStress)
{
  for (const std::uint64_t seed : { 3u, 7u })
  {
    const Topology topology = periodic_rve(150, seed);
    const SolidState solid  = uniform_solid_state(topology, g_solid);
    NetworkSystem system(topology, solid, MechanicsParameters());
    const NetworkState state = deformed_state(topology, g_solid, seed);
    const Eigen::Matrix2d D  = strain_rate_tensor({ { 3e-3, -1e-3, 2e-3 } });
    const BoundaryConditions conditions = macro_conditions(D, -2e4);
    const NetworkSolution s            = system.solve(state, conditions);
    const Eigen::Matrix3d T            = system.macro_tangent(state, conditions);
    const double scale                 = T.norm();
    EXPECT_GT(scale, 0);
    EXPECT_LT((T - T.transpose()).norm(), 1e-10 * scale) << "reciprocity\n" << T;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (T + T.transpose()));
    EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-10 * scale) << eigen.eigenvalues().transpose();
    const Eigen::Vector3d predicted = T * engineering(D);
    const Eigen::Vector3d stress    = voigt(s.macro.effective_stress);
    EXPECT_LT((predicted - stress).norm(), 1e-10 * stress.norm())
        << predicted.transpose() << " vs " << stress.transpose();
    // Hill-Mandel: sigma' : D = sigma : D + P tr D = the micro dissipation per area.
    const double power = (s.macro.effective_stress.array() * D.array()).sum();
    EXPECT_NEAR(power, s.macro.dissipation, 1e-10 * s.macro.dissipation);
    const double total = (s.macro.stress.array() * D.array()).sum() + -2e4 * D.trace();
    // (sigma : D and P tr D nearly cancel: relative to the larger term.)
    EXPECT_NEAR(total, s.macro.dissipation, 1e-10 * (s.macro.dissipation + std::abs(2e4 * D.trace())));
    EXPECT_GT(s.macro.dissipation, 0);
    // The mass balance of the RVE: it draws tr(D) times its area.
    EXPECT_NEAR(s.macro.liquid_supply, D.trace() * s.macro.area, 1e-14 * std::abs(D.trace() * s.macro.area));
    EXPECT_NEAR(s.macro.area, deformed_area(topology.box, state.displacement_gradient), 1e-20);
    EXPECT_LT(s.mass_imbalance, 1e-10);
    EXPECT_LT(s.force_imbalance, 1e-10);
    EXPECT_LT(s.macro.contour_error, 1e-10);
  }
}

TEST(MacroLoad, APressureShiftMovesNoGrainAndShiftsOnlyTheTotalStress)
{
  const Topology topology = periodic_rve(120, 5);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkState state = deformed_state(topology, g_solid, 5);
  const Eigen::Matrix2d D  = strain_rate_tensor({ { -1e-3, 4e-3, -1e-3 } });
  const NetworkSolution a  = system.solve(state, macro_conditions(D, 0));
  const double shift       = 3.7e5;
  const NetworkSolution b  = system.solve(state, macro_conditions(D, shift));
  double v_scale = 0;
  for (const Point &v : a.grain_velocity)
    v_scale = std::max(v_scale, v.norm());
  for (unsigned g = 0; g < topology.n_grains(); ++g)
    EXPECT_LT((a.grain_velocity[g] - b.grain_velocity[g]).norm(), 1e-12 * v_scale) << "grain " << g;
  const double s_scale = a.macro.effective_stress.norm();
  EXPECT_LT((a.macro.effective_stress - b.macro.effective_stress).norm(), 1e-10 * s_scale);
  EXPECT_LT((b.macro.stress - a.macro.stress + shift * Eigen::Matrix2d::Identity()).norm(),
            1e-10 * (s_scale + shift));
  EXPECT_DOUBLE_EQ(b.macro.mean_pressure, shift);
}

TEST(MacroLoad, ResultDoesNotDependOnWhichImageStandsForAGrain)
{
  Topology topology        = periodic_rve(120, 11);
  const SolidState solid   = uniform_solid_state(topology, g_solid);
  NetworkState state       = deformed_state(topology, g_solid, 11);
  const Eigen::Matrix2d D  = strain_rate_tensor({ { 2e-3, 1e-3, 1.5e-3 } });
  const BoundaryConditions conditions = macro_conditions(D, 1e4);
  NetworkSolution a;
  Eigen::Matrix3d Ta;
  {
    NetworkSystem system(topology, solid, MechanicsParameters());
    a  = system.solve(state, conditions);
    Ta = system.macro_tangent(state, conditions);
  }
  // Grains 5 and 17 represented by images one period right and one up.
  const Point right(topology.box.width, 0), up(0, topology.box.height);
  move_to_image(topology, state, 5, right);
  move_to_image(topology, state, 17, up);
  check_topology(topology);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkSolution b  = system.solve(state, conditions);
  const Eigen::Matrix3d Tb = system.macro_tangent(state, conditions);
  const Eigen::Matrix2d F  = Eigen::Matrix2d::Identity() + state.displacement_gradient;
  double v_scale           = 0;
  for (const Point &v : a.grain_velocity)
    v_scale = std::max(v_scale, v.norm());
  for (unsigned g = 0; g < topology.n_grains(); ++g)
  {
    // The image moves with V + D F shift: the same motion of the material.
    const Point expected = a.grain_velocity[g] + (g == 5 ? Point(D * F * right) : g == 17 ? Point(D * F * up) : Point::Zero());
    EXPECT_LT((b.grain_velocity[g] - expected).norm(), 1e-10 * v_scale) << "grain " << g;
  }
  for (unsigned v = 0; v < topology.n_vertices(); ++v)
    EXPECT_NEAR(a.vertex_pressure[v], b.vertex_pressure[v], 1e-9 * std::abs(a.macro.effective_stress.norm())) << "vertex " << v;
  EXPECT_LT((a.macro.stress - b.macro.stress).norm(), 1e-10 * a.macro.stress.norm());
  EXPECT_LT((Ta - Tb).norm(), 1e-10 * Ta.norm());
}

TEST(MacroLoad, UniformTranslationOfTheGrainsChangesNothing)
{
  const Topology topology = periodic_rve(100, 2);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  NetworkSystem system(topology, solid, MechanicsParameters());
  NetworkState state            = deformed_state(topology, g_solid, 2);
  const BoundaryConditions load = macro_conditions(strain_rate_tensor({ { 1e-3, 2e-3, -3e-3 } }), 0);
  const NetworkSolution a       = system.solve(state, load);
  for (Point &d : state.displacement)
    d += Point(3e-7, -1e-7);
  const NetworkSolution b = system.solve(state, load);
  EXPECT_LT((a.macro.stress - b.macro.stress).norm(), 1e-12 * a.macro.stress.norm());
  for (unsigned g = 0; g < topology.n_grains(); ++g)
    EXPECT_LT((a.grain_velocity[g] - b.grain_velocity[g]).norm(), 1e-12 * 1e-3 * topology.box.width);
}

TEST(MacroLoad, UndrainedRveTakesTheDeviatoricPartAndExchangesNoLiquid)
{
  const Topology topology = periodic_rve(120, 9);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkState state  = deformed_state(topology, g_solid, 9);
  const Eigen::Matrix2d D   = strain_rate_tensor({ { 3e-3, 1e-3, 1e-3 } });
  const double P            = -5e4;
  const BoundaryConditions c = macro_conditions(D, P, MacroFeeding::undrained);
  EXPECT_DOUBLE_EQ(c.macro.strain_rate.trace(), 0);
  const NetworkSolution s   = system.solve(state, c);
  const Eigen::Matrix3d T   = system.macro_tangent(state, c);
  EXPECT_EQ(s.macro.liquid_supply, 0);
  EXPECT_LT(s.mass_imbalance, 1e-10);
  EXPECT_LT((T * Eigen::Vector3d(1, 1, 0)).norm(), 1e-12 * T.norm()) << "a volumetric rate does nothing";
  // Undrained the tangent is the deviatoric response to dev D (d sigma / d e
  // at fixed P): symmetric and positive semi-definite.
  const Eigen::Matrix2d deviatoric_stress =
      s.macro.effective_stress - 0.5 * s.macro.effective_stress.trace() * Eigen::Matrix2d::Identity();
  const Eigen::Vector3d stress = voigt(deviatoric_stress);
  EXPECT_LT((T * engineering(D) - stress).norm(), 1e-10 * stress.norm());
  EXPECT_LT((T - T.transpose()).norm(), 1e-10 * T.norm()) << "symmetric";
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (T + T.transpose())).eigenvalues().minCoeff(),
            -1e-10 * T.norm()) << "positive semi-definite";
  EXPECT_NEAR(0.5 * s.macro.stress.trace(), -P, 1e-10 * std::abs(P)) << "P is the mean total pressure";
  const double power = (s.macro.effective_stress.array() * c.macro.strain_rate.array()).sum();
  EXPECT_NEAR(power, s.macro.dissipation, 1e-10 * s.macro.dissipation);
}

TEST(MacroLoad, PerVertexSupplyAlsoBalancesButChangesTheStress)
{
  const Topology topology = periodic_rve(150, 4);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkState state = deformed_state(topology, g_solid, 4);
  const Eigen::Matrix2d D  = strain_rate_tensor({ { 4e-3, 0, 0 } });
  const NetworkSolution a  = system.solve(state, macro_conditions(D, 0, MacroFeeding::drained, SupplyRule::liquid_area));
  const NetworkSolution b  = system.solve(state, macro_conditions(D, 0, MacroFeeding::drained, SupplyRule::per_vertex));
  EXPECT_LT(b.mass_imbalance, 1e-10);
  const double power = (b.macro.effective_stress.array() * D.array()).sum();
  EXPECT_NEAR(power, b.macro.dissipation, 1e-10 * b.macro.dissipation);
  EXPECT_NEAR(a.macro.liquid_supply, b.macro.liquid_supply, 1e-20);
  // Different rules, different flows: measured in docs/theory.md section 11.
  EXPECT_GT(std::abs(a.macro.effective_stress(0, 0) - b.macro.effective_stress(0, 0)),
            1e-6 * std::abs(a.macro.effective_stress(0, 0)));
  std::cout << "[ measured ] liquid-area rule sigma'_xx = " << a.macro.effective_stress(0, 0)
            << " Pa, per-vertex rule " << b.macro.effective_stress(0, 0) << " Pa; dissipation "
            << a.macro.dissipation << " and " << b.macro.dissipation << " W/m^2\n";
}

TEST(MacroLoad, PeriodicPermeabilityAtTheReferenceEqualsComputePermeability)
{
  const Topology topology = periodic_rve(150, 3);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  MechanicsParameters mechanics;
  NetworkSystem system(topology, solid, mechanics);
  const Eigen::Matrix2d K = periodic_permeability(system, reference_state(topology), mechanics.material.viscosity);
  const PermeabilityResult r = compute_permeability(topology, solid, mechanics);
  EXPECT_LT((K - r.K).norm(), 1e-10 * r.K.norm());
}

TEST(MacroLoad, MovingPeriodicGrainsWithoutAMacroLoadIsAnError)
{
  const Topology topology = periodic_rve(100, 3);
  NetworkSystem system(topology, uniform_solid_state(topology, g_solid), MechanicsParameters());
  try
  {
    system.solve(reference_state(topology), BoundaryConditions());
    FAIL();
  }
  catch (const MechanicsError &e)
  {
    EXPECT_STREQ(e.what(),
                 "moving grains in a periodic RVE need a macroscopic load (BoundaryConditions::macro): "
                 "without it periodic RVEs support fixed grains (permeability) only");
  }
}

namespace
{
  /**
   * The periodic Voronoi network of a hexagonal lattice of spacing @p s,
   * n_x grains per row and n_y rows (even) in the rectangle n_x s by
   * n_y s sqrt(3)/2, built by hand: CGAL's periodic triangulation needs a
   * square domain, and a hexagonal lattice is periodic only in a rectangle
   * of aspect n_x / (n_y sqrt(3)/2). Cells are regular hexagons of radius
   * s / sqrt(3).
   */
  Topology
  periodic_hexagonal_lattice(const unsigned n_x, const unsigned n_y, const double s)
  {
    const double dy = s * std::sqrt(3.) / 2, r = s / std::sqrt(3.);
    Topology t;
    t.box      = Box{ n_x * s, n_y * dy };
    t.boundary = BoundaryKind::periodic;
    const auto grain_at = [&](const long column, const long row)
    {
      const long rr = ((row % long(n_y)) + n_y) % n_y, cc = ((column % long(n_x)) + n_x) % n_x;
      return unsigned(rr * n_x + cc);
    };
    for (unsigned row = 0; row < n_y; ++row)
      for (unsigned c = 0; c < n_x; ++c)
      {
        Grain g;
        g.nucleus  = Point((row % 2 ? 0.5 * s : 0.) + c * s, row * dy);
        g.position = g.nucleus;
        t.grains.push_back(g);
      }
    // Vertices: corner x in units of s/2, y in units of r/2 (exact on this lattice).
    std::map<std::pair<long, long>, unsigned> vertex_of;
    const auto vertex = [&](const Point &p)
    {
      const long kx = ((std::lround(p.x() / (0.5 * s)) % long(2 * n_x)) + 2 * n_x) % (2 * n_x);
      const long ky = ((std::lround(p.y() / (0.5 * r)) % long(3 * n_y)) + 3 * n_y) % (3 * n_y);
      const auto [it, added] = vertex_of.emplace(std::make_pair(kx, ky), t.vertices.size());
      if (added)
      {
        Vertex v;
        v.position = Point(kx * 0.5 * s, ky * 0.5 * r);
        t.vertices.push_back(v);
      }
      return it->second;
    };
    const auto direction = [](const double degrees)
    { return Point(std::cos(degrees * M_PI / 180), std::sin(degrees * M_PI / 180)); };
    std::map<std::pair<unsigned, unsigned>, unsigned> channel_of; // (grain, direction k)
    for (unsigned g = 0; g < t.n_grains(); ++g)
    {
      Grain &grain      = t.grains[g];
      const unsigned row = g / n_x, column = g % n_x;
      for (unsigned k = 0; k < 6; ++k)
        grain.corners.push_back(grain.nucleus + r * direction(60. * k - 30));
      for (const Point &p : grain.corners)
        grain.vertices.push_back(vertex(p));
      for (unsigned k = 0; k < 6; ++k)
      {
        // Neighbour in direction 60 k: its lattice indices.
        static const int step_even[6][2] = { { 1, 0 }, { 0, 1 }, { -1, 1 }, { -1, 0 }, { -1, -1 }, { 0, -1 } };
        static const int step_odd[6][2]  = { { 1, 0 }, { 1, 1 }, { 0, 1 }, { -1, 0 }, { 0, -1 }, { 1, -1 } };
        const int *d          = row % 2 ? step_odd[k] : step_even[k];
        const unsigned b      = grain_at(long(column) + d[0], long(row) + d[1]);
        const Point seen      = grain.nucleus + s * direction(60. * k);
        const Point offset    = seen - t.grains[b].nucleus;
        Grain::Edge edge;
        if (g < b)
        {
          edge.index = t.n_channels();
          t.channels.push_back(make_channel(g,
                                            b,
                                            grain.nucleus,
                                            seen,
                                            { { grain.vertices[k], grain.vertices[(k + 1) % 6] } },
                                            { { grain.corners[k], grain.corners[(k + 1) % 6] } },
                                            offset));
          channel_of[{ g, k }] = edge.index;
        }
        else
          edge.index = channel_of.at({ b, (k + 3) % 6 });
        grain.edges.push_back(edge);
      }
    }
    count_grains_at_vertices(t);
    build_elementary_triangles(t);
    check_topology(t);
    return t;
  }
} // namespace

TEST(MacroLoad, HexagonalLatticeTangentIsIsotropicAndEqualsItsClosedForm)
{
  const double s = 100e-6, mu = 1.5e-3;
  for (const double g : { 0.85, 0.92, 0.96 })
  {
    const Topology topology = periodic_hexagonal_lattice(6, 6, s);
    ASSERT_EQ(topology.n_channels(), 3 * topology.n_grains());
    ASSERT_EQ(topology.n_vertices(), 2 * topology.n_grains());
    const SolidState solid = uniform_solid_state(topology, g);
    NetworkSystem system(topology, solid, MechanicsParameters());
    const NetworkState state            = reference_state(topology);
    const BoundaryConditions conditions = macro_conditions(strain_rate_tensor({ { 2e-3, -1e-3, 1e-3 } }), 0);
    const NetworkSolution solution      = system.solve(state, conditions);
    const Eigen::Matrix3d T             = system.macro_tangent(state, conditions);
    const double scale                  = T.norm();
    EXPECT_NEAR(T(0, 0), T(1, 1), 1e-8 * scale) << T;
    EXPECT_NEAR(T(2, 2), 0.5 * (T(0, 0) - T(0, 1)), 1e-8 * scale) << T;
    for (const auto &[i, j] : { std::pair{ 0, 2 }, std::pair{ 1, 2 }, std::pair{ 2, 0 }, std::pair{ 2, 1 } })
      EXPECT_LT(std::abs(T(i, j)), 1e-8 * scale) << "shear-normal coupling " << i << j << "\n" << T;
    // Closed form: a Bravais lattice moves affinely, every vertex at the same
    // pressure, so only squeeze (C2) and shear (C3) of the three channel
    // directions per grain dissipate: T = (s^2 / A_cell) sum_k C2 a a^T + C3 b b^T,
    // a = (n_x^2, n_y^2, n_x n_y), b = (-n_x n_y, n_x n_y, (n_x^2 - n_y^2)/2).
    const double L = std::sqrt(g) * s / std::sqrt(3.), h = 0.5 * s * (1 - std::sqrt(g));
    const double C2 = mu * std::pow(L / (2 * h), 3), C3 = mu * L / (2 * h);
    Eigen::Matrix3d closed = Eigen::Matrix3d::Zero();
    for (unsigned k = 0; k < 3; ++k)
    {
      const double nx = std::cos(k * M_PI / 3), ny = std::sin(k * M_PI / 3);
      const Eigen::Vector3d a(nx * nx, ny * ny, nx * ny), b(-nx * ny, nx * ny, 0.5 * (nx * nx - ny * ny));
      closed += C2 * a * a.transpose() + C3 * b * b.transpose();
    }
    closed *= s * s / (s * s * std::sqrt(3.) / 2);
    EXPECT_LT((T - closed).norm(), 1e-8 * closed.norm()) << "g = " << g << "\n" << T << "\nclosed form\n" << closed;
    EXPECT_LT(solution.mass_imbalance, 1e-10);
  }
}

TEST(MacroLoad, TheSteppingEngineRunsTheMacroscopicLoad)
{
  // The same engine as the tension test (StepEngine), with the macro load case.
  const Topology topology = periodic_rve(100, 6);
  const SolidState solid  = uniform_solid_state(topology, g_solid);
  MechanicsParameters mechanics;
  MacroLoadCase load(topology, mechanics);
  const Eigen::Matrix2d D = strain_rate_tensor({ { 4e-3, -2e-3, 1e-3 } });
  load.set_input(D, -1e3, 0);
  StepParameters steps; // Heun, closure control
  StepEngine engine(topology, solid, mechanics, steps, load, reference_state(topology));
  const double t1 = 0.5, t2 = 1.0;
  ASSERT_EQ(engine.advance_to(t1), RunStatus::completed);
  // A new macro step: another D from t1 on.
  const Eigen::Matrix2d D2 = strain_rate_tensor({ { -1e-3, 3e-3, 0 } });
  load.set_input(D2, -1e3, t1);
  ASSERT_EQ(engine.advance_to(t2), RunStatus::completed);
  const NetworkState &state = engine.result().final_state;
  // F = exp(D2 (t2 - t1)) exp(D t1) with Heun: second order.
  const auto expm = [](const Eigen::Matrix2d &A)
  {
    Eigen::Matrix2d E = Eigen::Matrix2d::Identity(), term = Eigen::Matrix2d::Identity();
    for (unsigned k = 1; k < 20; ++k)
    {
      term = term * A / double(k);
      E += term;
    }
    return E;
  };
  const Eigen::Matrix2d F = expm(D2 * (t2 - t1)) * expm(D * t1);
  EXPECT_LT((Eigen::Matrix2d::Identity() + state.displacement_gradient - F).norm(), 1e-8);
  EXPECT_NEAR(load.strain(t2), D.norm() * t1 + D2.norm() * (t2 - t1), 1e-15);
  // Every record: Hill-Mandel and the supply tr(D) A.
  ASSERT_GE(engine.result().history.size(), 3u);
  for (const StepRecord &r : engine.result().history)
  {
    const Eigen::Matrix2d &Dr = r.time <= t1 ? D : D2;
    if (r.time == 0 || r.time == t1)
      continue; // the load changes there
    const double power = r.effective_stress_xx * Dr(0, 0) + r.effective_stress_yy * Dr(1, 1) +
                         2 * r.effective_stress_xy * Dr(0, 1);
    const double area = deformed_area(topology.box, Eigen::Matrix2d::Zero());
    EXPECT_NEAR(power * area, r.dissipation, 2e-3 * r.dissipation) << "t = " << r.time; // area at the reference
    EXPECT_LT(r.mass_imbalance, 1e-10);
  }
  // At the end, exactly (the record has no cell area: there to the area change, 2e-3).
  const MacroAverages &end = engine.solution().macro;
  EXPECT_NEAR((end.effective_stress.array() * D2.array()).sum(), end.dissipation, 1e-10 * end.dissipation);
  EXPECT_NEAR(engine.solution().macro.liquid_supply, D2.trace() * engine.solution().macro.area, 1e-12 * std::abs(D2.trace() * engine.solution().macro.area));
}

TEST(MacroLoad, AClusterBridgedToItsOwnImageLocksTheRve)
{
  const Topology topology = periodic_hexagonal_lattice(6, 6, 100e-6);
  NetworkSystem system(topology, uniform_solid_state(topology, 0.9), MechanicsParameters());
  NetworkState state = reference_state(topology);
  // The horizontal films of the bottom row: a chain of 6 grains around the torus.
  for (unsigned c = 0; c < topology.n_channels(); ++c)
  {
    const Channel &ch = topology.channels[c];
    if (ch.grains[0] < 6 && ch.grains[1] < 6 && std::abs(ch.normal.y()) < 1e-12)
      state.bridged[c] = 1;
  }
  const BoundaryConditions load = macro_conditions(strain_rate_tensor({ { 1e-3, 0, 0 } }), 0);
  try
  {
    system.solve(state, load);
    FAIL() << "no LockedError";
  }
  catch (const LockedError &e)
  {
    EXPECT_STREQ(e.what(),
                 "the RVE has locked: grain 0 (cluster of 6 grains) is bridged to its own periodic "
                 "image: a rigid cluster spanning the periodic cell cannot follow the macroscopic "
                 "strain rate");
  }
}
