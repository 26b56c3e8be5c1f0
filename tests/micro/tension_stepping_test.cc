// The tension test's stepping (issue 12, items 4-9): the closure bound on
// the corrected half-widths, closure events at d/2, the coalescence rule
// under load, balances near locking, the sliding limit and lever lengths.

#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/tension_stepping.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <algorithm>
#include <cmath>

using namespace hottear::micro;
using hottear::micro::testing::hexagonal_lattice;
using hottear::micro::testing::random_box_rve;
using hottear::micro::testing::square_lattice;

namespace
{
  /** Half-widths and bridge flags of every accepted step, seen by the observer. */
  struct StepLog
  {
    std::vector<std::vector<double>> h;
    std::vector<std::vector<char>> bridged;

    std::function<void(const TensionStep &)>
    observer()
    {
      return [this](const TensionStep &s)
      {
        h.push_back(s.solution.channel_half_width);
        bridged.push_back(s.state.bridged);
      };
    }
  };

  /** Largest loss (h_k - h_k+1) / h_k of a film open at step k, and largest |h - d/2| / (d/2) of a
   * new bridge. */
  std::pair<double, double>
  losses_and_closure_errors(const StepLog &log, const double closed)
  {
    double loss = 0, closure = 0;
    for (std::size_t k = 1; k < log.h.size(); ++k)
      for (std::size_t c = 0; c < log.h[k].size(); ++c)
      {
        if (log.bridged[k - 1][c])
          continue;
        loss = std::max(loss, (log.h[k - 1][c] - log.h[k][c]) / log.h[k - 1][c]);
        if (log.bridged[k][c])
          closure = std::max(closure, std::abs(log.h[k][c] - closed) / closed);
      }
    return { loss, closure };
  }

  TensionParameters
  no_feeding(const double final_strain)
  {
    TensionParameters t;
    t.ideal_feeding = false;
    t.final_strain  = final_strain;
    return t;
  }

  /** Orientations of a square lattice: all equal (attractive boundaries) or alternating by 30
   * degrees (repulsive). */
  Topology
  closing_lattice(const bool repulsive)
  {
    Nuclei nuclei = square_lattice(6, 100e-6, false);
    for (std::size_t k = 0; k < nuclei.orientations.size(); ++k)
    {
      const unsigned i = k % 6, j = static_cast<unsigned>(k / 6);
      nuclei.orientations[k] = repulsive && (i + j) % 2 ? M_PI / 6 : 0.;
    }
    return tessellate(nuclei, BoundaryKind::box);
  }
} // namespace

// Item 6: the closure bound holds on the corrected (Heun) half-widths, and
// every bridge forms at d/2 within 1e-6 (before: losses up to 38.8 % at
// f = 0.3 and bridges at 2.482e-9 m < d/2 = 2.5e-9 m).
TEST(TensionStepping, ClosureBoundAndClosureEventsHoldOnTheCorrectedHalfWidths)
{
  const Topology topology = random_box_rve(200, 3);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  const double closed = 0.5 * mechanics.coalescence_distance;
  for (const StepControl control : { StepControl::closure, StepControl::fixed })
  {
    StepLog log;
    TensionParameters t = no_feeding(0.03);
    t.observer          = log.observer();
    StepParameters steps;
    steps.control = control;
    const TensionResult r =
        run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
    ASSERT_FALSE(r.closures.empty());
    const auto [loss, closure] = losses_and_closure_errors(log, closed);
    if (control == StepControl::closure)
    {
      EXPECT_LE(loss, steps.closure_fraction * (1 + 1e-9));
      EXPECT_NEAR(r.max_film_loss, loss, 1e-12);
    }
    EXPECT_LT(closure, 1e-6) << "control " << int(control);
    EXPECT_LT(r.max_closure_error, 1e-6);
  }
}

// Item 4, under load: a film pressed to d/2 bridges when its boundary is
// attractive; a repulsive one stays a film at d/2 (a rigid contact, not a
// bridge) when the temperature does not fall (frozen structure). Before,
// both bridged.
TEST(TensionStepping, RepulsiveFilmPressedToHalfTheDistanceStaysAFilm)
{
  MechanicsParameters mechanics;
  mechanics.coalescence_distance = 50e-9;
  const double closed            = 0.5 * mechanics.coalescence_distance;
  TensionParameters t            = no_feeding(0.2);
  StepParameters steps;
  steps.closure_fraction = 0.2;
  for (const bool repulsive : { false, true })
  {
    const Topology topology = closing_lattice(repulsive);
    const SolidState solid  = uniform_solid_state(topology, 0.96);
    const TensionResult r =
        run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
    if (!repulsive)
    {
      ASSERT_FALSE(r.closures.empty());
      EXPECT_TRUE(r.held.empty());
      continue;
    }
    ASSERT_FALSE(r.held.empty()) << "a repulsive film reached d/2";
    for (const auto &[c, strain] : r.held)
    {
      for (const auto &closure : r.closures)
        EXPECT_NE(closure.first, c) << "a held film is no bridge";
      EXPECT_GT(bridging_undercoolings(topology, t.coalescence)[c], 0);
      const double h =
          channel_geometry(topology, solid, solid_faces(topology, solid), r.final_state, c).h;
      EXPECT_NEAR(h, closed, 1e-6 * closed) << "held at d/2 (a rigid contact)";
    }
    // The last record counts the films held by its strain.
    std::size_t held_by_then = 0;
    for (const auto &entry : r.held)
      held_by_then += entry.second <= r.history.back().strain;
    EXPECT_EQ(r.history.back().n_held, held_by_then);
    std::size_t bridged_by_then = 0;
    for (const auto &entry : r.closures)
      bridged_by_then += entry.second <= r.history.back().strain;
    EXPECT_EQ(r.history.back().n_bridges, bridged_by_then);
    for (const auto &[c, strain] : r.closures)
      EXPECT_EQ(bridging_undercoolings(topology, t.coalescence)[c], 0)
          << "only attractive films bridge";
  }
}

// Item 4, under cooling: solidifying during the load, a film that reached
// d/2 (by deformation, solidification or both) bridges only once the
// temperature has fallen its Delta T_b below the temperature at which it
// got there; attractive ones bridge at once. Before, every film bridged
// at d/2 (a repulsive one with -0.10 K of the 0.727 K it needs).
TEST(TensionStepping, UnderCoolingRepulsiveFilmsBridgeOnlyAfterTheirUndercooling)
{
  const Topology topology = random_box_rve(100, 3);
  RveSolidification rve(topology, RveSolidificationParameters());
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.92;
  cool_to_solid_fraction(rve, cooling);
  NetworkState initial  = reference_state(topology);
  initial.bridged       = rve.bridged();
  const double T0       = rve.temperature();
  TensionParameters t   = no_feeding(0.03);
  const double rate     = -1.0;
  const TensionResult r = run_tension_test(topology,
                                           rve.solid_state(),
                                           MechanicsParameters(),
                                           t,
                                           StepParameters(),
                                           initial,
                                           {},
                                           &rve,
                                           rate);
  const std::vector<double> undercooling =
      bridging_undercoolings(topology, rve.parameters().coalescence);
  unsigned repulsive_bridges = 0;
  for (const auto &[c, strain] : r.closures)
  {
    const double T = T0 + rate * strain / t.strain_rate;
    ASSERT_FALSE(std::isnan(rve.closure_temperature()[c])) << "channel " << c;
    EXPECT_LE(T, rve.closure_temperature()[c] - undercooling[c] + 1e-9) << "channel " << c;
    repulsive_bridges += undercooling[c] > 0;
  }
  unsigned waiting = 0;
  for (const auto &[c, strain] : r.held)
    if (std::none_of(
            r.closures.begin(), r.closures.end(), [c = c](const auto &e) { return e.first == c; }))
    {
      ++waiting;
      EXPECT_GT(rve.temperature(), rve.closure_temperature()[c] - undercooling[c])
          << "channel " << c;
    }
  EXPECT_GT(r.closures.size(), 0u);
  EXPECT_GT(r.held.size(), 0u);
  // Measured: 6 repulsive films bridged after their undercooling, 9 still wait.
  EXPECT_GT(repulsive_bridges, 0u);
  EXPECT_GT(waiting, 0u);
  for (const TensionRecord &record : r.history)
  {
    EXPECT_LT(record.mass_imbalance, 1e-10) << "strain " << record.strain;
    EXPECT_LT(record.force_imbalance, 1e-10) << "strain " << record.strain;
  }
}

// Item 7: near locking without feeding, every row's balance stays below
// 1e-10 (iterative refinement), or the run stops with the message (before:
// 3.0e-6 and 4.6e-6 from strain 0.0349 on, with 4.57e9 Pa written as a result).
TEST(TensionStepping, BalancesHoldNearLockingOrTheRunStops)
{
  const Topology topology = random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  const TensionResult r   = run_tension_test(topology,
                                           solid,
                                           MechanicsParameters(),
                                           no_feeding(0.04),
                                           StepParameters(),
                                           reference_state(topology));
  ASSERT_GT(r.history.size(), 10u);
  for (const TensionRecord &record : r.history)
  {
    EXPECT_LT(record.mass_imbalance, 1e-10) << "strain " << record.strain;
    EXPECT_LT(record.force_imbalance, 1e-10) << "strain " << record.strain;
  }
  if (r.status == TensionStatus::unbalanced)
  {
    EXPECT_NE(r.end_reason.find("the balances cannot be restored"), std::string::npos);
  }
  EXPECT_TRUE(r.status == TensionStatus::locked || r.status == TensionStatus::unbalanced ||
              r.status == TensionStatus::completed)
      << status_name(r.status) << ": " << r.end_reason;
}

// Item 8: a face is flagged as slid past (the neighbour-revision trigger)
// exactly when the slip reaches the faces' own length (their overlap
// vanishing); the lever lengths keep L_ia + L_ja = L_a and L_ja - L_jb =
// -Delta_t there, the relation that closes the contours (so they are not
// clamped, docs/theory.md).
TEST(TensionStepping, FacesSlidPastTheirOwnLengthAreFlagged)
{
  const Topology topology = tessellate(hexagonal_lattice(6, 6, 100e-6, false), BoundaryKind::box);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  const SolidFaces faces  = solid_faces(topology, solid);
  // An interior channel (both grains away from the sides).
  unsigned c = 0;
  for (; c < topology.n_channels(); ++c)
  {
    const Point x = 0.5 * (topology.grains[topology.channels[c].grains[0]].nucleus +
                           topology.grains[topology.channels[c].grains[1]].nucleus);
    if (x.x() > 250e-6 && x.x() < 350e-6 && x.y() > 200e-6 && x.y() < 320e-6)
      break;
  }
  ASSERT_LT(c, topology.n_channels());
  const Channel &ch  = topology.channels[c];
  NetworkState state = reference_state(topology);
  const double L     = channel_geometry(topology, solid, faces, state, c).overlap.L;
  for (const double slip : { 0.3, 0.99, 1.01, 1.5 })
  {
    state.displacement[ch.grains[1]] = slip * L * ch.tangent;
    const ChannelOverlap o           = channel_geometry(topology, solid, faces, state, c).overlap;
    EXPECT_NEAR(o.L_ia + o.L_ja, o.L_a, 1e-15);
    EXPECT_NEAR(o.L_ib + o.L_jb, o.L_b, 1e-15);
    EXPECT_NEAR(o.L_ja - o.L_jb, -slip * L, 1e-15);
    // This channel and the parallel one on the far side of grain b slide
    // past (the other four faces of the hexagon slide by half as much).
    const std::vector<char> slid = faces_slid_past(topology, solid, faces, state);
    EXPECT_EQ(slid[c] != 0, slip >= 1) << "slip " << slip;
    EXPECT_EQ(std::count(slid.begin(), slid.end(), 1), slip >= 1 ? 2 : 0) << "slip " << slip;
  }
}

// Item 9: a tear ends the run with the status, its strain and the record of
// that moment. Here the first pore (I = 0.6 J/m^2, P_0 = -120 kPa, no
// feeding) runs away at once: two grains move apart across a film at
// thousands of times the pull velocity after the first step.
TEST(TensionStepping, TearEndsTheRunWithItsStrainAndKeepsThatRecord)
{
  const Topology topology = random_box_rve(200, 3);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  mechanics.impregnation_factor = 0.6;
  unsigned observed             = 0;
  TensionParameters t           = no_feeding(0.01);
  t.pressure                    = -120e3;
  t.cavitation                  = true;
  t.observer                    = [&](const TensionStep &) { ++observed; };
  const TensionResult r =
      run_tension_test(topology, solid, mechanics, t, StepParameters(), reference_state(topology));
  EXPECT_EQ(r.status, TensionStatus::torn);
  EXPECT_TRUE(r.ended_early);
  EXPECT_FALSE(r.pores.empty());
  EXPECT_EQ(r.history.size(), 2u);
  EXPECT_EQ(observed, 2u) << "the torn moment is observed (its pictures are kept)";
  EXPECT_DOUBLE_EQ(r.torn_strain, r.history.back().strain);
  EXPECT_EQ(r.end_reason.rfind("the RVE has torn at strain ", 0), 0u) << r.end_reason;
  EXPECT_NE(r.end_reason.find("times the load's velocity"), std::string::npos) << r.end_reason;
  EXPECT_STREQ(status_name(r.status), "torn");
  // Without pores nothing can tear: the same threshold, no cavitation.
  StepParameters low;
  low.tear_velocity_ratio = 0.5;
  const TensionResult intact = run_tension_test(
      topology, solid, MechanicsParameters(), no_feeding(0.002), low, reference_state(topology));
  EXPECT_EQ(intact.status, TensionStatus::completed) << intact.end_reason;
}

// Issue 12 (i): a sealed pocket whose volume must change. Its pinned level
// does not enforce its volume rate; growing, its liquid cavitates (a pore at
// p_c in its widest film), even without Load/Cavitation, since no finite
// pressure keeps it full. Before, the square lattice's run (repulsive,
// unfed) ended `unbalanced` at 1.672 % strain.
TEST(TensionStepping, GrowingSealedPocketCavitates)
{
  MechanicsParameters mechanics;
  mechanics.coalescence_distance = 50e-9;
  TensionParameters t            = no_feeding(0.2);
  StepParameters steps;
  steps.closure_fraction  = 0.2;
  const Topology topology = closing_lattice(true);
  const SolidState solid  = uniform_solid_state(topology, 0.96);
  const TensionResult r =
      run_tension_test(topology, solid, mechanics, t, steps, reference_state(topology));
  EXPECT_NE(r.status, RunStatus::unbalanced) << r.end_reason;
  ASSERT_FALSE(r.pores.empty()) << r.end_reason;
  for (const auto &[c, strain] : r.pores)
  {
    EXPECT_GT(strain, 0.0167);
    EXPECT_TRUE(is_pore(r.final_state, c));
    EXPECT_LT(r.final_state.pore_pressure[c], -mechanics.impregnation_factor / 1e-5)
        << "p_c = p_gas - I/h of a film thinner than 10 um";
  }
  for (const StepRecord &record : r.history)
    EXPECT_LE(record.mass_imbalance, steps.balance_tolerance);
  EXPECT_EQ(r.status, RunStatus::completed) << r.end_reason;
}
