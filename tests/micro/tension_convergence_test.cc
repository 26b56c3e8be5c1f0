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

// Item 6: near locking without feeding (200 grains, uniform g = 0.92, seed
// 1), Heun + closure control ends at the same strain to 1e-5 for f = 0.3,
// 0.1, 0.03 (measured 0.0348571, 0.0348523, 0.0348530), with the same status.
TEST(TensionConvergence, EndOfTheLoadPathConvergesAsTheClosureBoundTightens)
{
  const Topology topology = random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  TensionParameters t;
  t.ideal_feeding = false;
  t.final_strain  = 0.04;
  std::vector<double> end;
  std::vector<TensionStatus> status;
  for (const double f : { 0.3, 0.1, 0.03 })
  {
    StepParameters steps;
    steps.closure_fraction = f;
    const TensionResult r =
        run_tension_test(topology, solid, MechanicsParameters(), t, steps, reference_state(topology));
    ASSERT_TRUE(r.ended_early);
    end.push_back(r.history.back().strain);
    status.push_back(r.status);
    EXPECT_LE(r.max_film_loss, f * (1 + 1e-9));
  }
  EXPECT_EQ(status[0], status[2]);
  EXPECT_EQ(status[1], status[2]);
  EXPECT_NEAR(end[1], end[2], 1e-5);
  EXPECT_NEAR(end[0], end[2], 1e-5);
}

// Item 9: the cavitation scene's RVE (200 grains, seed 1, cooled by
// back-diffusion to gs = 0.92, no feeding, P_0 = -120 kPa): located
// nucleations make the first pore converge (to 4e-6 here; before 0.016539,
// 0.016488, 0.016441, each followed by a runaway of 100-600 times the pull
// velocity) and no grain runs away after it.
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
  t.final_strain  = 0.02;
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
  EXPECT_NEAR(first[1], first[2], 4e-6);
  EXPECT_NEAR(first[0], first[2], 8e-6);
}
