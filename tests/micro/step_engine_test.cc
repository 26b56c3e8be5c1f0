// The stepping engine as the RVE contract needs it (issue 14): advance_to
// lands on its end time and carries the step control across calls; a
// snapshot restored and redone repeats the straight run bit for bit.

#include <micro/mechanics/step_engine.h>
#include <micro/mechanics/tension_load.h>

#include <gtest/gtest.h>

#include "lattices.h"
#include "run_digest.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

using namespace hottear::micro;
using hottear::micro::testing::digest;

namespace
{
  /** The first line where two digests differ ("" when equal). */
  std::string
  first_difference(const std::vector<std::string> &a, const std::vector<std::string> &b)
  {
    for (std::size_t k = 0; k < std::max(a.size(), b.size()); ++k)
    {
      const std::string x = k < a.size() ? a[k] : "(none)";
      const std::string y = k < b.size() ? b[k] : "(none)";
      if (x != y)
        return "line " + std::to_string(k + 1) + ":\n  " + x + "\n  " + y;
    }
    return "";
  }

  struct Rve
  {
    Topology topology = hottear::micro::testing::random_box_rve(200, 3);
    SolidState solid  = uniform_solid_state(topology, 0.92);
  };

  const Rve &
  rve()
  {
    static const Rve r;
    return r;
  }
} // namespace

// Fixed steps of 2^-3 s at a strain rate of 2^-8 1/s: every time is exact
// in binary, so ten pieces of three steps end where the straight run's
// steps end, and no closure event comes before 1.47 % strain. Then the
// pieces are the straight run, bitwise.
TEST(StepEngine, TenPiecesEqualOneWhereThePieceEndsAreStepEnds)
{
  TensionParameters t;
  t.strain_rate  = std::ldexp(1.0, -8);
  t.final_strain = 30 * std::ldexp(1.0, -11);
  StepParameters steps;
  steps.control              = StepControl::fixed;
  steps.max_strain_increment = std::ldexp(1.0, -11);
  const TensionLoad load(rve().topology, MechanicsParameters(), t);
  const double T = load.end_time();
  ASSERT_EQ(T, 3.75);

  StepEngine straight(rve().topology,
                      rve().solid,
                      MechanicsParameters(),
                      steps,
                      load,
                      reference_state(rve().topology));
  ASSERT_EQ(straight.advance_to(T), RunStatus::completed);
  EXPECT_EQ(straight.time(), T);
  ASSERT_EQ(straight.result().n_steps, 30u);

  StepEngine pieces(rve().topology,
                    rve().solid,
                    MechanicsParameters(),
                    steps,
                    load,
                    reference_state(rve().topology));
  for (unsigned k = 1; k <= 10; ++k)
  {
    ASSERT_EQ(pieces.advance_to(T * k / 10), RunStatus::completed);
    EXPECT_EQ(pieces.time(), T * k / 10) << "lands exactly on the end of piece " << k;
  }
  EXPECT_TRUE(pieces.result().closures.empty() && pieces.result().held.empty());
  EXPECT_EQ(
      first_difference(digest("straight", straight.result()), digest("straight", pieces.result())),
      "");
}

// With the closure control the pieces' ends are extra step ends: the
// trajectories differ by the step control's error, not more. Measured:
// stress at 3 % strain 1 piece / 10 pieces differ by 2e-5 relative.
TEST(StepEngine, TenPiecesFollowOneToTheStepControlsAccuracy)
{
  TensionParameters t;
  t.final_strain = 0.03;
  const StepParameters steps;
  const TensionLoad load(rve().topology, MechanicsParameters(), t);
  const double T = load.end_time();
  StepEngine straight(rve().topology,
                      rve().solid,
                      MechanicsParameters(),
                      steps,
                      load,
                      reference_state(rve().topology));
  ASSERT_EQ(straight.advance_to(T), RunStatus::completed);
  StepEngine pieces(rve().topology,
                    rve().solid,
                    MechanicsParameters(),
                    steps,
                    load,
                    reference_state(rve().topology));
  for (unsigned k = 1; k <= 10; ++k)
  {
    ASSERT_EQ(pieces.advance_to(T * k / 10), RunStatus::completed);
    EXPECT_EQ(pieces.time(), T * k / 10);
    EXPECT_EQ(pieces.result().history.back().time, T * k / 10) << "a record at every piece's end";
  }
  const StepRecord &a = straight.result().history.back();
  const StepRecord &b = pieces.result().history.back();
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_NEAR(b.stress_xx, a.stress_xx, 1e-3 * std::abs(a.stress_xx));
  std::cout << "stress at " << a.strain << ": 1 piece " << a.stress_xx << " Pa, 10 pieces "
            << b.stress_xx << " Pa (relative " << (b.stress_xx - a.stress_xx) / a.stress_xx
            << "), steps " << straight.result().n_steps << " and " << pieces.result().n_steps
            << "\n";
  EXPECT_EQ(straight.result().closures.size(), pieces.result().closures.size());
  EXPECT_EQ(straight.result().held.size(), pieces.result().held.size());
  // The carried proposal: the pieces take at most one extra step per piece end.
  EXPECT_LE(pieces.result().n_steps, straight.result().n_steps + 10);
}

// advance, snapshot, advance further, restore, advance again = the straight
// run, bitwise: closures, held films, pores and solidification included.
TEST(StepEngine, RestoreThenRedoEqualsTheStraightRun)
{
  struct Case
  {
    const char *name;
    bool feeding, cavitation, solidifying;
    double pressure;
  };
  for (const Case &c : { Case{ "fed", true, false, false, 0. },
                         Case{ "cavitation", false, true, false, -120e3 },
                         Case{ "solidifying", true, false, true, 0. } })
  {
    SCOPED_TRACE(c.name);
    const Topology topology = hottear::micro::testing::random_box_rve(c.solidifying ? 100 : 200, 3);
    const SolidState uniform = uniform_solid_state(topology, 0.92);
    std::optional<RveSolidification> cooled;
    NetworkState initial = reference_state(topology);
    if (c.solidifying)
    {
      cooled.emplace(topology, RveSolidificationParameters());
      CoolingParameters cooling;
      cooling.target_solid_fraction = 0.9;
      cool_to_solid_fraction(*cooled, cooling);
      initial.bridged = cooled->bridged();
    }
    MechanicsParameters mechanics;
    mechanics.impregnation_factor = 1.0;
    TensionParameters t;
    t.ideal_feeding = c.feeding;
    t.pressure      = c.pressure;
    // (Solidifying to 4 % ends unbalanced: a sealed pocket, docs/theory.md.)
    t.final_strain = c.solidifying ? 0.02 : 0.04;
    const StepParameters steps;
    const TensionLoad load(topology, mechanics, t);
    // Snapshot at a quarter, a first try to three quarters, restore, redo
    // to five eighths and the end.
    const double T = load.end_time(), t1 = T / 4, t2 = 5 * T / 8, t3 = 3 * T / 4;
    const auto make = [&](std::optional<RveSolidification> &own)
    {
      EngineOptions options;
      options.cavitation = c.cavitation;
      if (c.solidifying)
      {
        own                  = *cooled;
        options.solidifying  = &*own;
        options.cooling_rate = -1;
      }
      return std::make_unique<StepEngine>(topology,
                                          c.solidifying ? cooled->solid_state() : uniform,
                                          mechanics,
                                          steps,
                                          load,
                                          initial,
                                          options);
    };
    std::optional<RveSolidification> own_a, own_b;
    const auto a = make(own_a), b = make(own_b);
    ASSERT_EQ(a->advance_to(t1), RunStatus::completed);
    a->snapshot();
    ASSERT_EQ(a->advance_to(t2), RunStatus::completed);
    ASSERT_EQ(a->advance_to(T), RunStatus::completed);

    ASSERT_EQ(b->advance_to(t1), RunStatus::completed);
    const StepEngine::Snapshot snap = b->snapshot();
    ASSERT_EQ(b->advance_to(t3), RunStatus::completed);
    const std::size_t tried = b->result().history.size();
    b->restore(snap);
    EXPECT_EQ(b->time(), t1);
    EXPECT_LT(b->result().history.size(), tried);
    ASSERT_EQ(b->advance_to(t2), RunStatus::completed);
    ASSERT_EQ(b->advance_to(T), RunStatus::completed);
    EXPECT_GT(a->result().closures.size() + a->result().held.size() + a->result().pores.size(), 0u)
        << "events after the snapshot";
    if (c.cavitation)
      EXPECT_FALSE(a->result().pores.empty());
    EXPECT_EQ(first_difference(digest(c.name, a->result()), digest(c.name, b->result())), "");
    if (c.solidifying)
      EXPECT_EQ(own_a->temperature(), own_b->temperature());
  }
}

TEST(StepEngine, AdvanceToCannotGoBackAndAnEndedRunStaysEnded)
{
  TensionParameters t;
  t.ideal_feeding        = false;
  t.final_strain         = 0.04;
  const SolidState dense = uniform_solid_state(rve().topology, 0.96);
  const StepParameters steps;
  const TensionLoad load(rve().topology, MechanicsParameters(), t);
  StepEngine engine(
      rve().topology, dense, MechanicsParameters(), steps, load, reference_state(rve().topology));
  ASSERT_EQ(engine.advance_to(0.5), RunStatus::completed);
  EXPECT_EQ(hottear::micro::testing::message_of<std::invalid_argument>(
                [&]() { engine.advance_to(0.25); }),
            "StepEngine::advance_to: the end time 0.25 s lies before the current time 0.5 s");
  const RunStatus status = engine.advance_to(load.end_time());
  ASSERT_NE(status, RunStatus::completed) << "the dense unfed RVE ends early";
  EXPECT_TRUE(engine.ended());
  const std::size_t n = engine.result().history.size();
  EXPECT_EQ(engine.advance_to(load.end_time()), status);
  EXPECT_EQ(engine.result().history.size(), n);
}
