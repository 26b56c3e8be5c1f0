// The RVE solidification driver: triangles at one temperature, coalescence
// (attractive / repulsive), clusters, isolated liquid, shrinkage flow.

#include <micro/base/exceptions.h>
#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>

using namespace hottear::micro;
using hottear::micro::testing::hexagonal_lattice;
using hottear::micro::testing::message_of;

namespace
{
  Topology
  random_rve(const unsigned n, const std::uint64_t seed = 2)
  {
    return hottear::micro::testing::random_box_rve(n, seed);
  }

  /** Grains in a row along x, 50 um apart, orientations as given. */
  Topology
  row_of_grains(const std::vector<double> &orientations)
  {
    Nuclei n;
    n.box = Box{ 50e-6 * orientations.size(), 50e-6 };
    for (std::size_t k = 0; k < orientations.size(); ++k)
      n.positions.emplace_back(25e-6 + 50e-6 * k, 25e-6);
    n.orientations = orientations;
    return tessellate(n, BoundaryKind::box);
  }

  /** Scheil, a coalescence distance of 2 um (films close at g = (1 - 1/25)^2), Delta T_b = 5 K at high angles. */
  RveSolidificationParameters
  coalescence_case()
  {
    RveSolidificationParameters p;
    p.model                            = SolidificationModel::scheil;
    p.coalescence.coalescence_distance = 2e-6;
    p.coalescence.boundary_thickness   = 5e-9;
    p.coalescence.high_angle_energy    = 0.32 + 5 * 1.1e6 * 5e-9;
    return p;
  }
} // namespace

TEST(TemperatureHistory, ConstantRateAndTable)
{
  const TemperatureHistory c = TemperatureHistory::constant_rate(930, -1);
  EXPECT_DOUBLE_EQ(c.temperature(10), 920);
  const TemperatureHistory t = TemperatureHistory::table({ { 0, 930 }, { 10, 910 }, { 20, 905 } });
  EXPECT_DOUBLE_EQ(t.temperature(5), 920);
  EXPECT_DOUBLE_EQ(t.temperature(15), 907.5);
  EXPECT_DOUBLE_EQ(t.temperature(30), 905);
  EXPECT_EQ(message_of<InputError>([] { TemperatureHistory::table({ { 0, 930 }, { 10, 910 }, { 10, 905 } }); }),
            "temperature table point 2 at 10 s does not come after point 1 at 10 s");
  EXPECT_EQ(message_of<InputError>([] { TemperatureHistory::table({ { 1, 930 } }); }),
            "temperature table point 0 is at 1 s: the table must start at 0 s");
}

TEST(RveSolidification, ScheilRveFollowsTheClosedFormAndStopsAtTheTarget)
{
  const Topology topology = random_rve(100);
  RveSolidificationParameters p;
  p.model = SolidificationModel::scheil;
  RveSolidification rve(topology, p);
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.9;
  const CoolingResult r         = cool_to_solid_fraction(rve, cooling);
  ASSERT_TRUE(r.reached);
  EXPECT_NEAR(rve.solid_fraction(), 0.9, 1e-6);
  EXPECT_NEAR(scheil_solid_fraction(p.alloy, rve.temperature()), rve.solid_fraction(), 1e-12)
    << "every triangle follows Scheil at the same temperature";
  for (std::size_t k = 1; k < r.history.size(); ++k)
  {
    EXPECT_LT(r.history[k].temperature, r.history[k - 1].temperature);
    EXPECT_GE(r.history[k].solid_fraction, r.history[k - 1].solid_fraction);
  }
  EXPECT_NEAR(r.history.back().time * 1.0, (liquidus_temperature(p.alloy) - rve.temperature()) / 1.0, 1e-9);
}

TEST(RveSolidification, BackDiffusionFilmsNarrowMonotonically)
{
  const Topology topology = random_rve(50);
  RveSolidification rve(topology, RveSolidificationParameters());
  std::vector<double> g_before = rve.solid_state().channel_solid_fraction;
  const double T_liquidus      = liquidus_temperature(rve.parameters().alloy);
  for (int k = 1; k <= 60; ++k)
  {
    rve.advance(T_liquidus - k, 1);
    const auto &g = rve.solid_state().channel_solid_fraction;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      EXPECT_GE(g[c], g_before[c]) << "channel " << c << " at step " << k;
    g_before = g;
  }
  // Narrow channels (small H) are further solidified: the Fourier-number effect.
  unsigned narrow = 0, wide = 0;
  for (unsigned c = 0; c < topology.n_channels(); ++c)
  {
    if (topology.channels[c].height < topology.channels[narrow].height)
      narrow = c;
    if (topology.channels[c].height > topology.channels[wide].height)
      wide = c;
  }
  EXPECT_GT(g_before[narrow], g_before[wide]);
}

TEST(RveSolidification, AttractiveBoundaryBridgesWhenItsFilmCloses)
{
  const Topology topology = row_of_grains({ 0.1, 0.1 });
  ASSERT_EQ(topology.n_channels(), 1u);
  RveSolidification rve(topology, coalescence_case());
  const double g_close = (1 - 1e-6 / 25e-6) * (1 - 1e-6 / 25e-6);
  double T             = rve.temperature();
  while (!rve.bridged()[0] && T > 830)
    rve.advance(T -= 0.05, 0.05);
  ASSERT_TRUE(rve.bridged()[0]);
  EXPECT_NEAR(scheil_solid_fraction(rve.parameters().alloy, rve.closure_temperature()[0]), g_close, 2e-3);
  EXPECT_EQ(rve.closure_temperature()[0], T) << "bridged in the step the film closed";
}

TEST(RveSolidification, RepulsiveBoundaryWaitsForItsUndercooling)
{
  const Topology topology = row_of_grains({ 0.0, M_PI / 6 }); // 30 degrees: a high-angle boundary
  RveSolidification rve(topology, coalescence_case());
  const double dT_b = bridging_undercooling(M_PI / 6, rve.parameters().coalescence);
  ASSERT_NEAR(dT_b, 5, 1e-9);
  double T = rve.temperature();
  while (std::isnan(rve.closure_temperature()[0]) && T > 830)
    rve.advance(T -= 0.05, 0.05);
  const double T_close = rve.closure_temperature()[0];
  ASSERT_FALSE(std::isnan(T_close));
  EXPECT_FALSE(rve.bridged()[0]);
  while (!rve.bridged()[0] && T > 830)
  {
    // Held at h = d/2 while it waits.
    EXPECT_NEAR(25e-6 * (1 - std::sqrt(rve.solid_state().channel_solid_fraction[0])), 1e-6, 1e-12);
    rve.advance(T -= 0.05, 0.05);
  }
  EXPECT_NEAR(T_close - T, dT_b, 0.05 + 1e-9);
}

TEST(RveSolidification, ClustersGrowThroughChainsAndLiquidGetsIsolated)
{
  const Topology topology = row_of_grains({ 0.1, 0.1, 0.1, 0.1 });
  RveSolidification rve(topology, coalescence_case());
  double T = rve.temperature();
  while (rve.n_bridges() < 3 && T > 830)
    rve.advance(T -= 0.1, 0.1);
  const PercolationStatistics s = percolation_statistics(topology, rve.bridged());
  EXPECT_EQ(s.n_clusters, 1u);
  EXPECT_EQ(s.largest_cluster_fraction, 1.0);
}

TEST(RveSolidification, HexagonalArrayKeepsTheClosedFormPermeabilityAlongThePath)
{
  const double s          = 100e-6;
  const Topology topology = tessellate(hexagonal_lattice(6, 8, s, false), BoundaryKind::box);
  RveSolidificationParameters p;
  p.model = SolidificationModel::scheil;
  RveSolidification rve(topology, p);
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.95;
  cooling.temperature_step      = 5;
  unsigned checked              = 0;
  cool_to_solid_fraction(rve, cooling, [&](SolidificationRecord &r) {
    if (r.solid_fraction < 0.5)
      return;
    const PermeabilityResult K = compute_permeability(topology, rve.solid_state(), MechanicsParameters());
    const double g             = rve.solid_state().channel_solid_fraction[0];
    EXPECT_NEAR(K.K(0, 0), hexagonal_permeability(s, g), 1e-8 * hexagonal_permeability(s, g)) << "gs " << r.solid_fraction;
    EXPECT_NEAR(K.K(1, 1), hexagonal_permeability(s, g), 1e-8 * hexagonal_permeability(s, g));
    ++checked;
  });
  EXPECT_GT(checked, 3u);
}

TEST(RveSolidification, ShrinkageOfSolidifyingFacesIsFedThroughTheBoundary)
{
  const Topology topology = random_rve(100);
  RveSolidification rve(topology, RveSolidificationParameters());
  const double T0 = rve.temperature();
  rve.advance(T0 - 20, 20);
  rve.advance(T0 - 21, 1);
  const std::vector<double> w = rve.shrinkage_velocities();
  NetworkSystem system(topology, rve.solid_state(), MechanicsParameters());
  BoundaryConditions c;
  c.fix_all_grains          = true;
  c[Side::top].fix_pressure = true;
  const NetworkSolution s   = system.solve(reference_state(topology), c, w);
  double demand = 0, supply = 0;
  for (unsigned k = 0; k < topology.n_channels(); ++k)
  {
    EXPECT_GE(w[k], 0);
    demand += w[k] * (system.faces().channel[k][0].length() + system.faces().channel[k][1].length());
  }
  for (const double q : s.vertex_supply)
    supply += q;
  EXPECT_GT(demand, 0);
  EXPECT_NEAR(supply, demand, 1e-10 * demand) << "solidification shrinkage drawn from the fed side";
  EXPECT_LT(s.mass_imbalance, 1e-10);
}

TEST(RveSolidification, DeformingWhileSolidifyingConservesMassWithTheShrinkageSource)
{
  const Topology topology = random_rve(100);
  RveSolidification rve(topology, RveSolidificationParameters());
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.9;
  cool_to_solid_fraction(rve, cooling);
  const double gs0 = rve.solid_fraction();
  TensionParameters t;
  t.final_strain = 0.01;
  StepParameters steps;
  // Frozen structure and the same structure solidifying at -1 K/s during the pull.
  const TensionResult frozen =
    run_tension_test(topology, rve.solid_state(), MechanicsParameters(), t, steps, reference_state(topology));
  NetworkState initial = reference_state(topology);
  initial.bridged      = rve.bridged();
  const TensionResult cooling_run = run_tension_test(
    topology, rve.solid_state(), MechanicsParameters(), t, steps, initial, {}, &rve, -1.0);
  ASSERT_FALSE(cooling_run.ended_early) << cooling_run.end_reason;
  ASSERT_GT(cooling_run.history.size(), 3u);
  for (const TensionRecord &r : cooling_run.history)
  {
    EXPECT_LT(r.mass_imbalance, 1e-10) << "strain " << r.strain;
    EXPECT_LT(r.force_imbalance, 1e-10) << "strain " << r.strain;
  }
  for (std::size_t k = 1; k < cooling_run.history.size(); ++k)
  {
    EXPECT_GE(cooling_run.history[k].solid_fraction, cooling_run.history[k - 1].solid_fraction);
    EXPECT_LT(cooling_run.history[k].temperature, cooling_run.history[k - 1].temperature);
  }
  // 2.5 s of cooling at -1 K/s solidifies further, and the shrinkage draws more liquid in.
  EXPECT_GT(cooling_run.history.back().solid_fraction, gs0 + 1e-4);
  EXPECT_NEAR(cooling_run.history.front().temperature - cooling_run.history.back().temperature,
              t.final_strain / t.strain_rate, 1e-9);
  EXPECT_GT(cooling_run.history[1].feeding_rate, frozen.history[1].feeding_rate);
}

TEST(RveSolidification, PastTheEutecticNothingFlowsAndTheTargetIsNotReached)
{
  const Topology topology = random_rve(60);
  RveSolidification rve(topology, RveSolidificationParameters());
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.99999; // beyond the last liquid: the eutectic jumps past it
  const CoolingResult r         = cool_to_solid_fraction(rve, cooling);
  EXPECT_TRUE(rve.eutectic_reached());
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(rve.n_bridges(), topology.n_channels());
  const PermeabilityResult K = compute_permeability(topology, rve.solid_state(), MechanicsParameters(), 1.0,
                                                    { { true, true } }, rve.bridged());
  EXPECT_EQ(K.K.norm(), 0.0) << "no liquid: exactly zero, not round-off";
}
