// The tension test's stepping (issue 12, items 4-9): the closure bound on
// the corrected half-widths, closure events at d/2, the coalescence rule
// under load, balances near locking, the sliding limit and lever lengths.

#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/tension_stepping.h>
#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>

using namespace hottear::micro;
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

  /** Largest loss (h_k - h_k+1) / h_k of a film open at step k, and largest |h - d/2| / (d/2) of a new bridge. */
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

  /** Orientations of a square lattice: all equal (attractive boundaries) or alternating by 30 degrees (repulsive). */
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
// attractive; a repulsive one stays a film at d/2, held by its lubrication
// resistance, when the temperature does not fall (frozen structure).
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
      EXPECT_FALSE(r.final_state.bridged[c]) << "channel " << c;
      EXPECT_GT(bridging_undercoolings(topology, t.coalescence)[c], 0);
      const double h = channel_geometry(topology, solid, solid_faces(topology, solid), r.final_state, c).h;
      EXPECT_GT(h, 0.99 * closed) << "held at d/2 by its lubrication resistance";
    }
    EXPECT_GT(r.min_held_ratio, 0.99);
    for (const auto &[c, strain] : r.closures)
      EXPECT_EQ(bridging_undercoolings(topology, t.coalescence)[c], 0) << "only attractive films bridge";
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
    EXPECT_NE(r.end_reason.find("the balances cannot be restored"), std::string::npos);
  EXPECT_TRUE(r.status == TensionStatus::locked || r.status == TensionStatus::unbalanced ||
              r.status == TensionStatus::completed)
      << status_name(r.status) << ": " << r.end_reason;
}

// Item 8: lever lengths stay on their faces beyond any slip, and the
// sliding limit is the faces' own length (their overlap vanishing).
TEST(TensionStepping, LeverLengthsAreClampedAndTheSlidingLimitIsTheFaceLength)
{
  const Topology topology = random_box_rve(50, 3);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  const SolidFaces faces  = solid_faces(topology, solid);
  unsigned c              = 0;
  while (topology.channels[c].grains[0] == topology.channels[c].grains[1])
    ++c;
  const Channel &ch  = topology.channels[c];
  NetworkState state = reference_state(topology);
  const double L     = channel_geometry(topology, solid, faces, state, c).overlap.L;
  for (const double slip : { 0.3, 0.99, 1.01, 2.5 })
  {
    state.displacement[ch.grains[1]] = slip * L * ch.tangent;
    const ChannelOverlap o           = channel_geometry(topology, solid, faces, state, c).overlap;
    for (const double lever : { o.L_ia, o.L_ja })
    {
      EXPECT_GE(lever, 0) << "slip " << slip;
      EXPECT_LE(lever, o.L_a) << "slip " << slip;
    }
    for (const double lever : { o.L_ib, o.L_jb })
    {
      EXPECT_GE(lever, 0) << "slip " << slip;
      EXPECT_LE(lever, o.L_b) << "slip " << slip;
    }
    EXPECT_NEAR(o.L_ia + o.L_ja, o.L_a, 1e-15);
    EXPECT_NEAR(o.L_ib + o.L_jb, o.L_b, 1e-15);
    const std::string message = slid_past(topology, solid, faces, state);
    EXPECT_EQ(message.empty(), o.L_c > 0) << "slip " << slip << ": " << message;
  }
}
