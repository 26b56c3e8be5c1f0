// How a tension run ends (issue 12, item e): the torn verdict is
// frame-invariant, and a jammed RVE ends as locked without writing the
// diverging stresses of its last films.

#include <micro/mechanics/step_engine.h>
#include <micro/mechanics/tension_load.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <algorithm>
#include <cmath>

using namespace hottear::micro;
using hottear::micro::testing::random_box_rve;

namespace
{
  /** The tension test seen from a frame moving at -V0 in X: V0 added to every imposed velocity. */
  class ShiftedTension : public TensionLoad
  {
  public:
    ShiftedTension(const Topology &topology,
                   const MechanicsParameters &mechanics,
                   const TensionParameters &tension,
                   const double V0)
        : TensionLoad(topology, mechanics, tension), shifted(TensionLoad::conditions(0))
    {
      shifted[Side::left].velocity += V0;
      shifted[Side::right].velocity += V0;
    }

    const BoundaryConditions &
    conditions(double) const override
    {
      return shifted;
    }

  private:
    BoundaryConditions shifted;
  };

  struct Outcome
  {
    RunStatus status;
    double strain;
    std::string reason;
    double max_stress, initial_stress;
  };

  Outcome
  run(const Topology &topology,
      const SolidState &solid,
      const MechanicsParameters &mechanics,
      const TensionParameters &t,
      const double V0)
  {
    const ShiftedTension load(topology, mechanics, t, V0);
    EngineOptions options;
    options.cavitation = t.cavitation;
    StepEngine engine(
        topology, solid, mechanics, StepParameters(), load, reference_state(topology), options);
    const RunResult r = engine.run();
    double max_stress = 0;
    for (const StepRecord &h : r.history)
      max_stress = std::max(max_stress, std::abs(h.effective_stress_xx));
    return { r.status,
             r.history.back().strain,
             r.end_reason,
             max_stress,
             std::abs(r.history.front().effective_stress_xx) };
  }
} // namespace

// A uniform velocity of 200 pull velocities added to every imposed motion
// changes neither verdict nor strain. Before, the verdict used absolute
// grain speeds (> 100 V_pull): every shifted run was "torn" at its first
// step. A cavitating RVE whose first pore runs away (I = 0.6 J/m^2) is torn
// in both frames; a dense unfed one (g = 0.96) jams in both.
TEST(TensionVerdict, TornAndLockedDoNotDependOnTheFrame)
{
  const Topology topology = random_box_rve(200, 3);
  TensionParameters t;
  t.ideal_feeding     = false;
  t.final_strain      = 0.04;
  const double V_pull = t.strain_rate * topology.box.width;

  MechanicsParameters cavitating;
  cavitating.impregnation_factor = 0.6;
  TensionParameters pulled_apart = t;
  pulled_apart.pressure          = -120e3;
  pulled_apart.cavitation        = true;
  const SolidState loose         = uniform_solid_state(topology, 0.92);
  const SolidState dense         = uniform_solid_state(topology, 0.96);
  struct Case
  {
    const char *name;
    const SolidState &solid;
    const MechanicsParameters mechanics;
    const TensionParameters tension;
    RunStatus expected;
  };
  for (const Case &c : { Case{ "runaway pore", loose, cavitating, pulled_apart, RunStatus::torn },
                         Case{ "jam", dense, MechanicsParameters(), t, RunStatus::locked } })
  {
    SCOPED_TRACE(c.name);
    const Outcome at_rest = run(topology, c.solid, c.mechanics, c.tension, 0);
    const Outcome moving  = run(topology, c.solid, c.mechanics, c.tension, 200 * V_pull);
    EXPECT_EQ(at_rest.status, c.expected) << at_rest.reason;
    EXPECT_EQ(moving.status, at_rest.status) << moving.reason;
    EXPECT_NEAR(moving.strain, at_rest.strain, 1e-9 * at_rest.strain) << at_rest.reason << "\n"
                                                                      << moving.reason;
  }
}

// Jammed runs (g = 0.96, no feeding; seeds 1 and 3) end as locked, not
// torn, once the resistance has grown 10^6 times: the largest stress written
// is about 10^6 times the initial one (3.6e5 Pa), where before the runs
// went on to 1.04e10 Pa (seed 3, then "torn": grain 8 at 133 V_pull).
TEST(TensionVerdict, JammedRunsEndLockedWithoutAbsurdStresses)
{
  for (const unsigned seed : { 1u, 3u })
  {
    SCOPED_TRACE(seed);
    const Topology topology = random_box_rve(200, seed);
    TensionParameters t;
    t.ideal_feeding = false;
    t.final_strain  = 0.04;
    const Outcome jammed =
        run(topology, uniform_solid_state(topology, 0.96), MechanicsParameters(), t, 0);
    EXPECT_EQ(jammed.status, RunStatus::locked) << jammed.reason;
    EXPECT_EQ(jammed.reason.rfind("the RVE has jammed at strain ", 0), 0u) << jammed.reason;
    EXPECT_LT(jammed.max_stress, 2e6 * jammed.initial_stress);
    EXPECT_GT(jammed.max_stress, 1e5 * jammed.initial_stress) << "it did jam";
  }
}
