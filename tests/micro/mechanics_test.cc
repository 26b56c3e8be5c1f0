// The assembled RVE system (spec sections 4-6): balances, Terzaghi,
// linearity, permeability of a hexagonal array, solver agreement, closures.

#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>
#include <random>

using namespace hottear::micro;
using hottear::micro::testing::hexagonal_lattice;
using hottear::micro::testing::message_of;
using hottear::micro::testing::square_lattice;

namespace
{
  Topology
  random_rve(const unsigned n, const std::uint64_t seed = 3)
  {
    return hottear::micro::testing::random_box_rve(n, seed);
  }

  double
  relative_difference(const std::vector<Point> &a, const std::vector<Point> &b)
  {
    double difference = 0, size = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      difference = std::max(difference, (a[i] - b[i]).norm());
      size       = std::max(size, a[i].norm());
    }
    return difference / size;
  }

  TensionParameters
  tension(const bool feeding, const double pressure = 0)
  {
    TensionParameters t;
    t.ideal_feeding = feeding;
    t.pressure      = pressure;
    return t;
  }
} // namespace

TEST(Mechanics, MassAndForceBalanceAfterEverySolve)
{
  const Topology topology = random_rve(200);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  for (const bool feeding : { true, false })
  {
    MechanicsParameters mechanics;
    StepParameters steps;
    TensionParameters t = tension(feeding, -20e3);
    t.final_strain      = 0.004;
    const TensionResult r =
        run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
    ASSERT_FALSE(r.ended_early) << r.end_reason;
    ASSERT_GT(r.history.size(), 3u);
    for (const TensionRecord &record : r.history)
    {
      EXPECT_LT(record.mass_imbalance, 1e-10) << "strain " << record.strain;
      EXPECT_LT(record.force_imbalance, 1e-10) << "strain " << record.strain;
      EXPECT_LT(record.backward_error, 1e-12);
    }
    EXPECT_GT(r.history.back().stress_xx, 0) << "a pulled RVE is in tension";
  }
}

TEST(Mechanics, SymmetricIndefiniteFormIsSymmetric)
{
  const Topology topology = random_rve(50);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  NetworkSystem system(topology, solid, mechanics);
  system.solve(reference_state(topology), tension_conditions(topology.box, tension(false)));
  const Eigen::SparseMatrix<double> &A = system.scaled_matrix();
  const Eigen::SparseMatrix<double> At = A.transpose();
  EXPECT_LT((A - At).norm(), 1e-14 * A.norm());
  for (int r = 0; r < A.rows(); ++r)
    EXPECT_NEAR(std::abs(A.coeff(r, r)), 1.0, 1e-14) << "scaled to unit diagonal";
}

TEST(Mechanics, TerzaghiUniformPressureShiftMovesNoGrain)
{
  const Topology topology = random_rve(200);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  for (const bool feeding : { true, false })
  {
    NetworkSystem system(topology, solid, mechanics);
    const NetworkState state = reference_state(topology);
    // Solved in absolute pressures (no gauge shift), so that the invariance
    // rests on the closed contours and the element alone.
    BoundaryConditions shifted = tension_conditions(topology.box, tension(feeding, 1e5));
    shifted.reference_pressure = 0;
    const NetworkSolution a =
        system.solve(state, tension_conditions(topology.box, tension(feeding, 0)));
    const NetworkSolution b = system.solve(state, shifted);
    EXPECT_LT(relative_difference(a.grain_velocity, b.grain_velocity), 1e-8);
    double pressure_scale = 0;
    for (const double p : a.vertex_pressure)
      pressure_scale = std::max(pressure_scale, std::abs(p));
    for (unsigned v = 0; v < topology.n_vertices(); ++v)
      EXPECT_NEAR(b.vertex_pressure[v] - a.vertex_pressure[v], 1e5, 1e-9 * (pressure_scale + 1e5))
          << "vertex " << v;
  }
}

TEST(Mechanics, TerzaghiHoldsForNonUniformSolidFractions)
{
  // The faces come from each grain's solid polygon, so contours close for
  // any solid fractions and a uniform pressure still pushes no grain.
  const Topology topology = random_rve(200);
  SolidState solid        = uniform_solid_state(topology, 0.9);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> g(0.85, 0.97);
  for (double &x : solid.channel_solid_fraction)
    x = g(random);
  for (double &x : solid.face_solid_fraction)
    x = g(random);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkState state = reference_state(topology);
  for (const bool feeding : { true, false })
  {
    const NetworkSolution a =
        system.solve(state, tension_conditions(topology.box, tension(feeding, 0)));
    const NetworkSolution b =
        system.solve(state, tension_conditions(topology.box, tension(feeding, 1e5)));
    EXPECT_LT(relative_difference(a.grain_velocity, b.grain_velocity), 1e-12)
        << "in the gauge p - P_0";
    EXPECT_LT(b.force_imbalance, 1e-10);
    // In absolute pressures the invariance holds to the rounding of 1e5 Pa
    // against viscous pressures of ~1 Pa (measured 2e-7).
    BoundaryConditions absolute = tension_conditions(topology.box, tension(feeding, 1e5));
    absolute.reference_pressure = 0;
    EXPECT_LT(relative_difference(a.grain_velocity, system.solve(state, absolute).grain_velocity),
              1e-5);
  }
}

TEST(Mechanics, ResponseIsLinearInStrainRate)
{
  const Topology topology = random_rve(100);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  StepParameters steps;
  steps.control              = StepControl::fixed;
  steps.max_strain_increment = 5e-4;
  TensionParameters slow = tension(false), fast = tension(false);
  slow.final_strain = fast.final_strain = 0.01;
  slow.strain_rate                      = 1e-3;
  fast.strain_rate                      = 1e-1;
  const TensionResult a =
      run_tension_test(topology, solid, mechanics, slow, steps, reference_state(topology));
  const TensionResult b =
      run_tension_test(topology, solid, mechanics, fast, steps, reference_state(topology));
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 1; k < a.history.size(); ++k)
  {
    EXPECT_NEAR(a.history[k].strain, b.history[k].strain, 1e-12);
    EXPECT_NEAR(a.history[k].stress_xx / slow.strain_rate,
                b.history[k].stress_xx / fast.strain_rate,
                1e-9 * std::abs(a.history[k].stress_xx / slow.strain_rate));
  }
}

// In the reference frame the channels hold all the liquid; in the junction
// frame the regions along the sides (gaps, mouths) hold a share whose rate
// the solution reports (tested in the pore test below and in frame_test.cc).
TEST(Mechanics, NoFeedingConservesTheLiquidArea)
{
  const Topology topology = random_rve(200);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  mechanics.flux_frame = FluxFrame::reference;
  StepParameters steps;
  TensionParameters t = tension(false, -50e3);
  t.final_strain      = 0.01;
  const TensionResult r =
      run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
  ASSERT_GT(r.history.size(), 5u);
  const double A0 = r.history.front().liquid_area;
  for (const TensionRecord &record : r.history)
  {
    if (record.n_bridges > 0)
      break; // a bridge takes its (d/2-thin) film out of the sum
    EXPECT_NEAR(record.liquid_area, A0, 1e-8 * A0) << "strain " << record.strain;
    EXPECT_NEAR(record.feeding_rate, 0, 1e-30);
  }
  // With ideal feeding the pull draws liquid in.
  const TensionResult fed =
      run_tension_test(topology, solid, mechanics, tension(true), steps, reference_state(topology));
  EXPECT_GT(fed.history.back().liquid_area, 1.001 * A0);
  EXPECT_GT(fed.history[1].feeding_rate, 0);
}

TEST(Mechanics, HexagonalArrayPermeabilityClosedForm)
{
  const double s = 100e-6;
  for (const double g : { 0.8, 0.92, 0.96 })
  {
    const Topology topology    = tessellate(hexagonal_lattice(10, 12, s, false), BoundaryKind::box);
    const SolidState solid     = uniform_solid_state(topology, g);
    const PermeabilityResult r = compute_permeability(topology, solid, MechanicsParameters());
    const double K             = hexagonal_permeability(s, g);
    EXPECT_NEAR(r.K(0, 0), K, 1e-8 * K) << "g = " << g;
    EXPECT_NEAR(r.K(1, 1), K, 1e-8 * K) << "g = " << g;
    EXPECT_NEAR(r.K_from_boundary_flux[0], K, 1e-8 * K);
    EXPECT_NEAR(r.K_from_boundary_flux[1], K, 1e-8 * K);
    EXPECT_LT(std::abs(r.K(0, 1)), 1e-8 * K);
    EXPECT_LT(std::abs(r.K(1, 0)), 1e-8 * K);
    EXPECT_LT(r.mass_imbalance, 1e-10);
  }
}

TEST(Mechanics, RandomPermeabilityIsSymmetricAndFollowsKozenyCarmanTrend)
{
  const Topology topology = random_rve(400);
  RandomNucleiParameters p;
  p.n_grains              = 400;
  p.seed                  = 3;
  const Topology periodic = tessellate(generate_random_nuclei(p), BoundaryKind::periodic);
  double previous         = INFINITY;
  for (const double g : { 0.85, 0.9, 0.95 })
  {
    const PermeabilityResult r =
        compute_permeability(periodic, uniform_solid_state(periodic, g), MechanicsParameters());
    EXPECT_NEAR(r.K(0, 1), r.K(1, 0), 1e-8 * r.K.norm()) << "Onsager symmetry of a periodic RVE";
    EXPECT_LT(r.K(0, 0), previous);
    previous = r.K(0, 0);
    const PermeabilityResult b =
        compute_permeability(topology, uniform_solid_state(topology, g), MechanicsParameters());
    EXPECT_NEAR(b.K_from_boundary_flux[0], b.K(0, 0), 1e-9 * b.K(0, 0));
    // Same order as the hexagonal array of the same grain size.
    const double hex = hexagonal_permeability(100e-6 * std::sqrt(M_PI / (2 * std::sqrt(3.))), g);
    EXPECT_GT(b.K(0, 0), 0.2 * hex);
    EXPECT_LT(b.K(0, 0), 5 * hex);
  }
}

TEST(Mechanics, ShrinkageFlowIsFedThroughTheBoundary)
{
  const Topology topology = random_rve(100);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  MechanicsParameters mechanics;
  NetworkSystem system(topology, solid, mechanics);
  BoundaryConditions c;
  c.fix_all_grains          = true;
  c[Side::top].fix_pressure = true;
  const double w            = 1e-8; // beta v*, m/s
  std::vector<double> shrinkage(topology.n_channels(), w);
  const NetworkSolution s = system.solve(reference_state(topology), c, shrinkage);
  double demand = 0, supply = 0;
  for (unsigned k = 0; k < topology.n_channels(); ++k)
    demand += 2 * w * interface_length(topology.channels[k].length, 0.9);
  for (const double q : s.vertex_supply)
    supply += q;
  EXPECT_NEAR(supply, demand, 1e-12 * demand);
  EXPECT_LT(s.mass_imbalance, 1e-10);
  double lowest = 0;
  for (const double p : s.vertex_pressure)
    lowest = std::min(lowest, p);
  EXPECT_LT(lowest, 0) << "feeding shrinkage needs a pressure drop away from the fed side";
}

TEST(Mechanics, SolversAndFormsAgree)
{
  const Topology topology             = random_rve(300);
  const SolidState solid              = uniform_solid_state(topology, 0.94);
  const NetworkState state            = reference_state(topology);
  const BoundaryConditions conditions = tension_conditions(topology.box, tension(false, -30e3));
  MechanicsParameters reference_parameters;
  reference_parameters.solver.backend = SolverBackend::klu;
  NetworkSystem reference(topology, solid, reference_parameters);
  const NetworkSolution r = reference.solve(state, conditions);
  for (const SolverBackend backend :
       { SolverBackend::klu, SolverBackend::mumps, SolverBackend::umfpack })
    for (const MatrixSymmetry symmetry :
         { MatrixSymmetry::symmetric_indefinite, MatrixSymmetry::unsymmetric })
      for (const ConstraintMethod method :
           { ConstraintMethod::elimination, ConstraintMethod::penalty })
      {
        MechanicsParameters p;
        p.solver.backend  = backend;
        p.solver.symmetry = symmetry;
        p.constraints     = method;
        NetworkSystem system(topology, solid, p);
        const NetworkSolution s = system.solve(state, conditions);
        const double tolerance  = method == ConstraintMethod::penalty ? 1e-8 : 1e-9;
        EXPECT_LT(relative_difference(r.grain_velocity, s.grain_velocity), tolerance)
            << to_string(backend) << " " << static_cast<int>(symmetry) << " "
            << static_cast<int>(method);
        EXPECT_NEAR(
            s.side_reaction[1], r.side_reaction[1], tolerance * std::abs(r.side_reaction[1]));
        EXPECT_LT(s.backward_error, 1e-12);
      }
}

TEST(Mechanics, ClosingFilmsBecomeBridgesAtTheLocatedStrain)
{
  // Square lattice pulled in X without feeding: the horizontal films
  // (normal Y) give their liquid to the opening vertical ones and close.
  const Topology topology = tessellate(square_lattice(6, 100e-6, false), BoundaryKind::box);
  const SolidState solid  = uniform_solid_state(topology, 0.96);
  MechanicsParameters mechanics;
  mechanics.coalescence_distance = 50e-9;
  TensionParameters t            = tension(false);
  t.final_strain                 = 0.2;
  StepParameters steps;
  steps.closure_fraction = 0.2;
  const TensionResult r =
      run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
  ASSERT_FALSE(r.closures.empty()) << "films closed";
  const auto [channel, strain] = r.closures.front();
  EXPECT_NEAR(std::abs(topology.channels[channel].normal.y()), 1.0, 1e-12)
      << "a horizontal film closes";
  // The record at the closure strain has the channel bridged and its grains moving together.
  bool found = false;
  for (const TensionRecord &record : r.history)
    if (std::abs(record.strain - strain) < 1e-15)
    {
      found = true;
      EXPECT_GE(record.n_bridges, 1u);
    }
  EXPECT_TRUE(found);
  const Channel &c = topology.channels[channel];
  EXPECT_EQ(r.final_solution.grain_velocity[c.grains[0]],
            r.final_solution.grain_velocity[c.grains[1]]);
  // A finer closure bound locates the same closure strain to its accuracy.
  StepParameters fine   = steps;
  fine.closure_fraction = 0.02;
  const TensionResult f =
      run_tension_test(topology, solid, mechanics, t, fine, reference_state(topology));
  ASSERT_FALSE(f.closures.empty());
  EXPECT_NEAR(f.closures.front().second, strain, 0.05 * strain);
  // Adaptive Heun agrees as well.
  StepParameters adaptive = steps;
  adaptive.scheme         = TimeScheme::heun;
  adaptive.control        = StepControl::adaptive;
  const TensionResult h =
      run_tension_test(topology, solid, mechanics, t, adaptive, reference_state(topology));
  ASSERT_FALSE(h.closures.empty());
  EXPECT_NEAR(h.closures.front().second, f.closures.front().second, 0.05 * strain);
}

TEST(Mechanics, ClusterSpanningThePulledSidesLocksTheRve)
{
  // One grain touches all four sides: left fixes V_X = 0, right pulls it.
  Nuclei one;
  one.box = Box{ 100e-6, 100e-6 };
  one.positions.emplace_back(50e-6, 50e-6);
  one.orientations        = { 0.1 };
  const Topology topology = tessellate(one, BoundaryKind::box);
  const TensionResult r   = run_tension_test(topology,
                                           uniform_solid_state(topology, 0.9),
                                           MechanicsParameters(),
                                           tension(true),
                                           StepParameters(),
                                           reference_state(topology));
  EXPECT_TRUE(r.ended_early);
  EXPECT_EQ(r.end_reason,
            "the RVE has locked: grain 0 spans the left and right sides, which impose different "
            "velocities");
  EXPECT_TRUE(r.history.empty());
}

TEST(Mechanics, FreeGrainIsReportedByName)
{
  Nuclei one;
  one.box = Box{ 100e-6, 100e-6 };
  one.positions.emplace_back(50e-6, 50e-6);
  one.orientations        = { 0.1 };
  const Topology topology = tessellate(one, BoundaryKind::box);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  NetworkSystem system(topology, solid, MechanicsParameters());
  BoundaryConditions c;
  c[Side::left].fix_velocity = true;
  EXPECT_EQ(message_of<MechanicsError>([&] { system.solve(reference_state(topology), c); }),
            "grain 0 is free in Y: no liquid film resists its motion and nothing is imposed on it");
}

TEST(Mechanics, SealedPocketsArePinnedNotSingular)
{
  // Bridge every other channel at both ends of one interior channel: its
  // film becomes a liquid pocket inside one rigid cluster, whose pressure
  // level pushes no grain and is undetermined.
  const Topology topology = random_rve(60);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  NetworkState state      = reference_state(topology);
  unsigned pocket         = invalid_index;
  for (unsigned c = 0; c < topology.n_channels() && pocket == invalid_index; ++c)
    if (topology.vertices[topology.channels[c].vertices[0]].sides == 0 &&
        topology.vertices[topology.channels[c].vertices[1]].sides == 0)
      pocket = c;
  ASSERT_NE(pocket, invalid_index);
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    for (const unsigned v : topology.channels[pocket].vertices)
      if (c != pocket &&
          (topology.channels[c].vertices[0] == v || topology.channels[c].vertices[1] == v))
        state.bridged[c] = 1;
  const TensionParameters t = tension(true, 1e4);
  NetworkSystem system(topology, solid, MechanicsParameters());
  const NetworkSolution s = system.solve(state, tension_conditions(topology.box, t));
  EXPECT_EQ(s.n_sealed_pockets, 1u);
  // The smaller vertex is pinned; the other sits at the same pressure (the
  // cluster moves rigidly: no flux relative to the junctions; frame_test.cc).
  const auto &ends = topology.channels[pocket].vertices;
  EXPECT_EQ(s.vertex_pressure[std::min(ends[0], ends[1])], 1e4);
  EXPECT_NEAR(s.vertex_pressure[std::max(ends[0], ends[1])], 1e4, 1e-12 * 1e4);
  EXPECT_LT(s.mass_imbalance, 1e-10);
  EXPECT_LT(s.force_imbalance, 1e-10);

  // With all grains at rest and no side pressure the whole network is one sealed pocket.
  BoundaryConditions c;
  c.fix_all_grains           = true;
  const NetworkSolution rest = system.solve(reference_state(topology), c);
  EXPECT_EQ(rest.n_sealed_pockets, 1u);
  for (const double p : rest.vertex_pressure)
    EXPECT_EQ(p, 0.0);
}

TEST(Mechanics, ImposedVertexFluxLeavesThroughTheFedSide)
{
  const Topology topology = random_rve(100);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  NetworkSystem system(topology, solid, MechanicsParameters());
  BoundaryConditions c;
  c.fix_all_grains          = true;
  c[Side::top].fix_pressure = true;
  c.vertex_supply.assign(topology.n_vertices(), 0);
  unsigned inner = 0;
  while (topology.vertices[inner].sides != 0)
    ++inner;
  c.vertex_supply[inner]  = 1e-9;
  const NetworkSolution s = system.solve(reference_state(topology), c);
  double out              = 0;
  for (const double q : s.vertex_supply)
    out += q;
  EXPECT_NEAR(out, -1e-9, 1e-12 * 1e-9) << "what is injected leaves through the top";
  EXPECT_LT(s.mass_imbalance, 1e-10);
  for (unsigned v = 0; v < topology.n_vertices(); ++v)
    if (s.vertex_is_liquid[v])
    {
      EXPECT_LE(s.vertex_pressure[v], s.vertex_pressure[inner] * (1 + 1e-12))
          << "the source is the maximum";
    }

  // A sealed network cannot take any liquid.
  BoundaryConditions sealed      = c;
  sealed[Side::top].fix_pressure = false;
  EXPECT_EQ(message_of<MechanicsError>([&] { system.solve(reference_state(topology), sealed); }),
            "the liquid pocket of vertex 0 is sealed (its pressure moves no grain) but is supplied "
            "1e-09 m^2/s of "
            "liquid: no solution");
}

TEST(Mechanics, ImposedGrainForceActsLinearly)
{
  const Topology topology = random_rve(100);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  NetworkSystem system(topology, solid, MechanicsParameters());
  TensionParameters t        = tension(false);
  t.strain_rate              = 0; // nothing pulled: only the force loads the RVE
  BoundaryConditions c       = tension_conditions(topology.box, t);
  const NetworkSolution rest = system.solve(reference_state(topology), c);
  c.grain_force.assign(topology.n_grains(), Point::Zero());
  c.grain_force[topology.n_grains() / 2] = Point(1e-3, -2e-3);
  const NetworkSolution one              = system.solve(reference_state(topology), c);
  c.grain_force[topology.n_grains() / 2] *= 2;
  const NetworkSolution two = system.solve(reference_state(topology), c);
  EXPECT_LT(one.force_imbalance, 1e-10);
  EXPECT_GT(two.grain_velocity[topology.n_grains() / 2].norm(), 0);
  for (unsigned s = 0; s < 4; ++s)
    EXPECT_NEAR(two.side_reaction[s] - rest.side_reaction[s],
                2 * (one.side_reaction[s] - rest.side_reaction[s]),
                1e-9 * std::abs(one.side_reaction[s]) + 1e-18);
}

// A NetworkSolution solved into again (storage reused, as the time loop does)
// equals a fresh one, also after the layout changed (a bridge: fewer clusters,
// fewer unknowns) and back.
TEST(Mechanics, SolvingIntoAKeptSolutionEqualsAFreshSolve)
{
  const Topology topology             = random_rve(200);
  const SolidState solid              = uniform_solid_state(topology, 0.92);
  const BoundaryConditions conditions = tension_conditions(topology.box, tension(false, -20e3));
  NetworkState moved                  = reference_state(topology);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> shift(-2e-8, 2e-8);
  for (Point &u : moved.displacement)
    u = Point(shift(random), shift(random));
  NetworkState bridged                       = moved;
  bridged.bridged[topology.n_channels() / 2] = 1;

  NetworkSystem kept_system(topology, solid, MechanicsParameters());
  NetworkSolution kept;
  for (const NetworkState *state : { &moved, &bridged, &moved })
  {
    kept_system.solve(*state, conditions, {}, kept);
    NetworkSystem fresh_system(topology, solid, MechanicsParameters());
    const NetworkSolution fresh = fresh_system.solve(*state, conditions);
    ASSERT_EQ(kept.grain_velocity.size(), fresh.grain_velocity.size());
    EXPECT_EQ(kept.cluster_reaction.size(), fresh.cluster_reaction.size());
    EXPECT_EQ(relative_difference(kept.grain_velocity, fresh.grain_velocity), 0);
    EXPECT_EQ(kept.vertex_pressure, fresh.vertex_pressure);
    EXPECT_EQ(kept.channel_half_width, fresh.channel_half_width);
    EXPECT_EQ(kept.side_reaction, fresh.side_reaction);
    EXPECT_EQ(kept.dissipation, fresh.dissipation);
    EXPECT_EQ(kept.mass_imbalance, fresh.mass_imbalance);
    EXPECT_EQ(kept.force_imbalance, fresh.force_imbalance);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      EXPECT_EQ(kept.channel_flux[c], fresh.channel_flux[c]) << "channel " << c;
      EXPECT_EQ(kept.channel_force[c][0], fresh.channel_force[c][0]) << "channel " << c;
    }
  }
}

// Large strain with ideal feeding: grains slide along their films until a
// pair has moved past a quarter grain diameter; the load path then stops
// with a message naming the two grains (the channel list is out of date),
// and what was computed before is kept.
TEST(Mechanics, NeighbourChangeStopsTheLoadPath)
{
  const Topology topology = random_rve(50);
  const SolidState solid  = uniform_solid_state(topology, 0.80);
  TensionParameters t     = tension(true);
  t.final_strain          = 2.0;
  StepParameters steps;
  steps.max_steps = 20000;
  const TensionResult r =
      run_tension_test(topology, solid, MechanicsParameters(), t, steps, reference_state(topology));
  ASSERT_TRUE(r.ended_early);
  EXPECT_NE(r.end_reason.find("have slid past each other (channel"), std::string::npos)
      << r.end_reason;
  EXPECT_EQ(r.status, TensionStatus::neighbours_changed);
  // Faces slid past their own length before (flagged, the revision trigger).
  EXPECT_FALSE(r.slid_faces.empty());
  EXPECT_LT(r.slid_faces.front().second, r.history.back().strain);
  EXPECT_NE(r.end_reason.find("the neighbours have changed"), std::string::npos) << r.end_reason;
  ASSERT_GT(r.history.size(), 2u);
  EXPECT_LT(r.history.back().strain, t.final_strain);
  // The stop happens once some slip exceeds max(L, D/4) = 25 um here, at a
  // strain of the order of that over the grain size.
  // (measured: grains 22 and 33 at strain 0.074, slip 26.4 um past a 26.2 um face).
  EXPECT_GT(r.history.back().strain, 0.05);
  EXPECT_LT(r.history.back().strain, 0.2);
}

// A pore (spec section 6): its channel carries no liquid, its vertices sit
// at the pore pressure p_gas - I/h, its gas pushes both faces, and the
// liquid it pushes into the network is exactly the liquid area's growth
// when nothing is fed.
TEST(Mechanics, PoreHoldsItsVerticesAtThePorePressureAndFeedsTheLiquid)
{
  const Topology topology = random_rve(200);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  mechanics.pore_gas_pressure         = 2e3;
  const BoundaryConditions conditions = tension_conditions(topology.box, tension(false, -20e3));
  NetworkState state                  = reference_state(topology);
  state.pore.assign(topology.n_channels(), 0);
  state.pore_pressure.assign(topology.n_channels(), 0);
  // An interior channel away from the sides.
  unsigned pore = 0;
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    if (topology.vertices[topology.channels[c].vertices[0]].sides == 0 &&
        topology.vertices[topology.channels[c].vertices[1]].sides == 0)
    {
      pore = c;
      break;
    }
  state.pore[pore]          = 1;
  state.pore_pressure[pore] = 2e3 - mechanics.impregnation_factor / half_width(topology.channels[pore].height, 0.92);
  NetworkSystem system(topology, solid, mechanics);
  const NetworkSolution s = system.solve(state, conditions);
  const Channel &ch       = topology.channels[pore];
  const double h          = s.channel_half_width[pore];
  EXPECT_NEAR(h, half_width(ch.height, 0.92), 1e-18);
  const double p_pore = 2e3 - mechanics.impregnation_factor / h;
  for (const unsigned v : ch.vertices)
    EXPECT_NEAR(s.vertex_pressure[v], p_pore, 1e-9 * std::abs(p_pore)) << "vertex " << v;
  EXPECT_EQ(s.channel_flux[pore][0], 0);
  EXPECT_EQ(s.channel_flux[pore][1], 0);
  EXPECT_NEAR(
      (s.channel_force[pore][0] - p_pore * system.faces().channel[pore][0].length() * ch.normal)
          .norm(),
      0,
      1e-12 * std::abs(p_pore) * ch.length);
  EXPECT_LT(s.mass_imbalance, 1e-10);
  EXPECT_LT(s.force_imbalance, 1e-10);
  // The pore's suction (-I/h ~ -2 MPa) draws the liquid: it pushes no
  // liquid in, it takes it out of the network.
  EXPECT_LT(s.pore_supply, 0);

  // Liquid area rate sum over liquid channels of (L_a + L_b) dh/dt, with
  // dh/dt = (V_b - V_a).n / 2: the pores' supply, nothing being fed.
  double rate = 0, scale = 0;
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    if (c != pore)
    {
      const Channel &k = topology.channels[c];
      const double L =
          system.faces().channel[c][0].length() + system.faces().channel[c][1].length();
      const double dh =
          0.5 * (s.grain_velocity[k.grains[1]] - s.grain_velocity[k.grains[0]]).dot(k.normal);
      rate += L * dh;
      scale += std::abs(L * dh);
    }
  double fed = 0;
  for (const double q : s.vertex_supply)
    fed += q;
  EXPECT_EQ(fed, 0);
  // (junction frame: the regions along the sides take or give their share)
  EXPECT_NEAR(rate + s.vertex_region_rate, s.pore_supply, 1e-9 * scale);

  // Without the pore the same RVE draws no liquid from anywhere.
  state.pore[pore]              = 0;
  const NetworkSolution without = system.solve(state, conditions);
  EXPECT_EQ(without.pore_supply, 0);
}

// The cavitation scene of spec section 6 (uniform g = 0.92 here): without
// feeding the suction grows with the strain until the mean pressure of the
// widest films reaches p_c = -I/h; they become pores, which then hold their
// vertices at p_c: no liquid channel is ever left below its cavitation
// pressure, the gas area grows, and the stress stays far below that of the
// same run without cavitation (which locks with unbounded suction).
TEST(Mechanics, PoresNucleateWhereThePressureReachesTheCavitationPressure)
{
  const Topology topology = random_rve(200);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  mechanics.impregnation_factor = 1.0;
  StepParameters steps;
  TensionParameters t = tension(false, -120e3);
  t.final_strain      = 0.04;
  t.cavitation        = true;
  const TensionResult with =
      run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
  t.cavitation = false;
  const TensionResult without =
      run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));

  ASSERT_FALSE(with.pores.empty());
  const double first_pore = with.pores.front().second;
  unsigned last_pores  = 0;
  double last_area     = 0;
  for (const TensionRecord &r : with.history)
  {
    EXPECT_EQ(r.n_cavitating, 0u) << "strain " << r.strain;
    EXPECT_GE(r.n_pores, last_pores);
    EXPECT_LT(r.mass_imbalance, 1e-10) << "strain " << r.strain;
    EXPECT_LT(r.force_imbalance, 1e-10) << "strain " << r.strain;
    if (r.strain > first_pore)
    {
      EXPECT_GT(r.pore_area, 0) << "strain " << r.strain;
      EXPECT_GE(r.pore_area, last_area * (1 - 1e-9)) << "strain " << r.strain;
    }
    last_pores = r.n_pores;
    last_area  = r.pore_area;
  }
  // Before the first pore both runs are the same run, until the cavitating
  // one shortens a step to locate the nucleation.
  std::size_t k = 0;
  for (; k < with.history.size() && with.history[k].strain < first_pore &&
         with.history[k].strain == without.history[k].strain;
       ++k)
    EXPECT_EQ(with.history[k].stress_xx, without.history[k].stress_xx) << "strain " << with.history[k].strain;
  ASSERT_GT(k, 10u);
  EXPECT_GE(first_pore, with.history[k - 1].strain);
  // The run without cavitation goes below p_c: that is where the pores came from.
  double lowest_margin = 0;
  for (const TensionRecord &r : without.history)
    lowest_margin = std::max(lowest_margin, double(r.n_cavitating));
  EXPECT_GT(lowest_margin, 0);
}

// The same pocket with non-uniform solid: the film's two faces now differ in
// length (clipping), which must not count as a net push on the one cluster
// enclosing it (it did, and left the pocket's pressure to a tiny coupling:
// every backend reported a singular matrix).
TEST(Mechanics, PocketInsideOneClusterIsSealedForNonUniformSolid)
{
  const Topology topology = random_rve(60);
  SolidState solid        = uniform_solid_state(topology, 0.92);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> g(0.88, 0.96);
  for (double &s : solid.channel_solid_fraction)
    s = g(random);
  for (double &s : solid.face_solid_fraction)
    s = g(random);
  NetworkState state = reference_state(topology);
  unsigned pocket    = invalid_index;
  for (unsigned c = 0; c < topology.n_channels() && pocket == invalid_index; ++c)
    if (topology.vertices[topology.channels[c].vertices[0]].sides == 0 &&
        topology.vertices[topology.channels[c].vertices[1]].sides == 0)
      pocket = c;
  ASSERT_NE(pocket, invalid_index);
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    for (const unsigned v : topology.channels[pocket].vertices)
      if (c != pocket && (topology.channels[c].vertices[0] == v || topology.channels[c].vertices[1] == v))
        state.bridged[c] = 1;
  NetworkSystem system(topology, solid, MechanicsParameters());
  const auto &faces = system.faces().channel[pocket];
  ASSERT_GT(std::abs(faces[0].length() - faces[1].length()), 1e-3 * faces[0].length());
  NetworkSolution s;
  ASSERT_NO_THROW(s = system.solve(state, tension_conditions(topology.box, tension(false, 1e4))));
  EXPECT_EQ(s.n_sealed_pockets, 1u);
  EXPECT_LT(s.force_imbalance, 1e-10);
  EXPECT_LT(s.backward_error, 1e-14);
}
