// The thermal model step by step (issue 11): advance_to() in pieces against
// run(), reject + restore + redo, output schedule independence.
#include <macro/thermal/thermal_model.h>

#include <gtest/gtest.h>

#include "step_compare.h"
#include "test_scenes.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>

namespace
{
  using namespace hottear::macro;
  using test_scenes::n_bitwise_differences;

  // run() with boundaries every 600 / pieces s against a loop of
  // advance_to() over the same boundaries; run() twice on one model.
  TEST(StepByStep, AdvanceToInOneTenAndSixtyPiecesMatchesRunBitwise)
  {
    std::map<unsigned int, ThermalState> final_states;
    for (const unsigned int pieces : { 1u, 10u, 60u })
    {
      ThermalParameters p = test_scenes::scheil_casting(2, 600.);
      p.time.macro_step   = 600. / pieces;
      ThermalModel<2> by_run(p, MPI_COMM_SELF);
      by_run.setup();
      by_run.run();
      const ThermalState after_run = by_run.save_state();
      EXPECT_EQ(after_run.time, 600.);

      ThermalModel<2> by_pieces(p, MPI_COMM_SELF);
      by_pieces.setup();
      for (unsigned int k = 1; k <= pieces; ++k)
      {
        by_pieces.advance_to(k * p.time.macro_step);
        EXPECT_EQ(by_pieces.time(), k * p.time.macro_step);
      }
      EXPECT_EQ(n_bitwise_differences(after_run, by_pieces.save_state()), 0u)
          << pieces << " pieces";
      EXPECT_EQ(n_bitwise_differences(by_run.temperature(), by_pieces.temperature()), 0u);
      EXPECT_GT(after_run.statistics.n_steps, 50);

      if (pieces == 10)
      {
        by_run.run(); // works more than once: from t = 0 again, the same bits
        EXPECT_EQ(n_bitwise_differences(after_run, by_run.save_state()), 0u);
      }
      final_states[pieces] = after_run;
    }
    // A fresh start at every boundary is part of the solution: the pieces
    // differ from each other (by about the time error), not from run().
    std::cout << "steps: 1 piece " << final_states[1].statistics.n_steps << ", 10 pieces "
              << final_states[10].statistics.n_steps << ", 60 pieces "
              << final_states[60].statistics.n_steps << std::endl;
  }

  // Every macro step first tried with twice the step, rejected, restored
  // and redone: the same bits as never rejecting.
  TEST(StepByStep, RejectRestoreRedoEqualsNotRejectingBitwise)
  {
    const ThermalParameters p = test_scenes::scheil_casting(2, 200.);
    ThermalModel<2> straight(p, MPI_COMM_SELF);
    straight.setup();
    ThermalModel<2> rejecting(p, MPI_COMM_SELF);
    rejecting.setup();
    for (unsigned int k = 1; k <= 20; ++k)
    {
      straight.advance_to(10. * k);
      const ThermalState saved = rejecting.save_state();
      const auto temperature   = rejecting.temperature();
      rejecting.advance_to(10. * k + 10.);
      rejecting.restore_state(saved);
      EXPECT_EQ(rejecting.time(), 10. * (k - 1));
      EXPECT_EQ(n_bitwise_differences(rejecting.temperature(), temperature), 0u);
      rejecting.advance_to(10. * k);
      ASSERT_EQ(n_bitwise_differences(straight.save_state(), rejecting.save_state()), 0u)
          << "after the redo of step " << k;
    }
    // The run crossed the liquidus somewhere, so the history was exercised.
    EXPECT_GT(straight.save_state().liquidus_time.max(), 0.);
  }

  // The output schedule only observes: output every 60, 10 and 1 s gives
  // the same bits (issue 11: 334 / 343 / 351 steps and bar-centre
  // T(600 s) 575.56339 / 575.56392 / 575.56392 K before).
  TEST(StepByStep, ResultsAreIndependentOfTheOutputIntervalBitwise)
  {
    std::map<double, std::vector<double>> bar_centre;
    std::vector<ThermalState> states;
    for (const double interval : { 60., 10., 1. })
    {
      ThermalParameters p    = test_scenes::scheil_casting(4, 600.);
      p.time.output_interval = interval;
      ThermalModel<2> model(p, MPI_COMM_SELF);
      model.setup();
      std::vector<double> at_minutes;
      model.add_observer(
          [&](const ThermalModel<2> &m)
          {
            const double t = m.time();
            if (std::abs(t - 60. * std::round(t / 60.)) < 1e-9)
              at_minutes.push_back(m.probe_values()[0].temperature);
          });
      model.run();
      states.push_back(model.save_state());
      bar_centre[interval] = at_minutes;
      std::cout << "output every " << interval << " s: " << model.statistics().n_steps
                << " steps, bar centre T(600 s) = " << std::setprecision(10)
                << at_minutes.back() << " K" << std::endl;
    }
    for (unsigned int i = 1; i < states.size(); ++i)
      EXPECT_EQ(n_bitwise_differences(states[0], states[i]), 0u);
    ASSERT_EQ(bar_centre[60.].size(), 11u);
    for (const double interval : { 10., 1. })
    {
      ASSERT_EQ(bar_centre[interval].size(), 11u);
      for (unsigned int i = 0; i < 11; ++i)
        EXPECT_EQ(std::memcmp(&bar_centre[60.][i], &bar_centre[interval][i], sizeof(double)), 0)
            << "output every " << interval << " s, t = " << 60 * i << " s";
    }
  }
} // namespace
