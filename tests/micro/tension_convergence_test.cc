// Slow convergence studies of the tension test's stepping (issue 12, items
// 6 and 9): the end of the load path and the first pore converge as the
// closure bound f tightens (docs/theory.md section 7 has the table).

#include <micro/mechanics/load_cases.h>
#include <micro/solidification/rve_solidification.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>

using namespace hottear::micro;
using hottear::micro::testing::random_box_rve;

// Item 6: without feeding (200 grains, uniform g = 0.92, seed 1), Heun +
// closure control reaches 4 % with a stress that converges as f tightens
// (measured 1.06499, 1.06544, 1.06546 Pa per the box's height at f = 0.3,
// 0.1, 0.03; 1.09830, 1.09877, 1.09879 Pa per the side's length), every
// accepted step within the bound and the same films closing.
TEST(TensionConvergence, StressWithoutFeedingConvergesAsTheClosureBoundTightens)
{
  const Topology topology = random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  TensionParameters t;
  t.ideal_feeding = false;
  t.final_strain  = 0.04;
  std::vector<double> stress;
  std::vector<std::size_t> events;
  for (const double f : { 0.3, 0.1, 0.03 })
  {
    StepParameters steps;
    steps.closure_fraction = f;
    const TensionResult r  = run_tension_test(
        topology, solid, MechanicsParameters(), t, steps, reference_state(topology));
    ASSERT_EQ(r.status, TensionStatus::completed) << r.end_reason;
    stress.push_back(r.history.back().stress_xx);
    events.push_back(r.closures.size() + r.held.size());
    EXPECT_LE(r.max_film_loss, f * (1 + 1e-9));
    EXPECT_LT(r.max_closure_error, 1e-6);
  }
  EXPECT_EQ(events[0], events[2]);
  EXPECT_EQ(events[1], events[2]);
  EXPECT_NEAR(stress[1], stress[2], 1e-4 * stress[2]);
  EXPECT_NEAR(stress[0], stress[2], 1e-3 * stress[2]);
  EXPECT_LT(std::abs(stress[1] - stress[2]), std::abs(stress[0] - stress[2]));
}

// Item 9: the cavitation scene's RVE (200 grains, seed 1, cooled by
// back-diffusion to gs = 0.92, no feeding, P_0 = -120 kPa): located
// nucleations make the first pore converge (before, in the source's frame:
// 0.016539, 0.016488, 0.016441, each followed by a runaway of 100-600 times
// the pull velocity) and no grain runs away after it.
TEST(TensionConvergence, FirstPoreConvergesAndTheRveDoesNotRunAway)
{
  const Topology topology = random_box_rve(200, 1);
  RveSolidification rve(topology, RveSolidificationParameters());
  CoolingParameters cooling;
  cooling.target_solid_fraction = 0.92;
  cool_to_solid_fraction(rve, cooling);
  NetworkState initial = reference_state(topology);
  initial.bridged      = rve.bridged();
  TensionParameters t;
  t.ideal_feeding = false;
  t.pressure      = -120e3;
  t.cavitation    = true;
  t.final_strain  = 0.022;
  std::vector<double> first;
  for (const double f : { 0.3, 0.1, 0.03 })
  {
    StepParameters steps;
    steps.closure_fraction = f;
    const TensionResult r =
        run_tension_test(topology, rve.solid_state(), MechanicsParameters(), t, steps, initial);
    ASSERT_FALSE(r.pores.empty());
    EXPECT_NE(r.status, TensionStatus::torn) << r.end_reason;
    first.push_back(r.pores.front().second);
  }
  // Measured 0.0192601, 0.0192530 (?), 0.0192511: converging as f falls.
  EXPECT_NEAR(first[0], first[2], 1.5e-5);
  EXPECT_LT(std::abs(first[1] - first[2]), std::abs(first[0] - first[2]));
}
