// The tension test through the stepping engine against stored references
// (issue 14, "One stepping engine"): every record field, every event and
// the final displacements of the load cases the other tests use (fed,
// unfed, cavitating, solidifying during the load, every step control and
// scheme), written in hexadecimal floating point so that "equal" means
// bit-identical. The references were produced by the stepping loop before it
// became the engine (main at febc6db, TensionRun); where later commits change
// the physics on purpose they regenerate the file and say by how much.
//
// Regenerate: HOTTEAR_WRITE_ENGINE_REFERENCE=1 micro_tests --gtest_filter='EngineReference.*'

#include <micro/mechanics/load_cases.h>
#include <micro/solidification/rve_solidification.h>

#include <gtest/gtest.h>

#include "lattices.h"
#include "run_digest.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace hottear::micro;

namespace
{
  using hottear::micro::testing::digest;

  const std::string reference_file = std::string(HOTTEAR_TEST_DATA_DIR) + "/engine_reference.txt";

  /** The runs of the reference: the load cases and step controls the other tests use. */
  std::vector<std::string>
  all_runs()
  {
    std::vector<std::string> lines;
    const auto append = [&](const std::vector<std::string> &more)
    { lines.insert(lines.end(), more.begin(), more.end()); };

    const Topology topology = hottear::micro::testing::random_box_rve(200, 3);
    const SolidState solid  = uniform_solid_state(topology, 0.92);
    for (const bool feeding : { true, false })
    {
      TensionParameters t;
      t.ideal_feeding = feeding;
      t.final_strain  = 0.04;
      append(digest(feeding ? "fed" : "unfed",
                    run_tension_test(topology,
                                     solid,
                                     MechanicsParameters(),
                                     t,
                                     StepParameters(),
                                     reference_state(topology))));
    }
    {
      TensionParameters t;
      t.pressure     = -20e3;
      t.final_strain = 0.01;
      StepParameters fixed;
      fixed.scheme  = TimeScheme::forward_euler;
      fixed.control = StepControl::fixed;
      append(
          digest("euler_fixed",
                 run_tension_test(
                     topology, solid, MechanicsParameters(), t, fixed, reference_state(topology))));
      StepParameters adaptive;
      adaptive.control = StepControl::adaptive;
      t.final_strain   = 0.02;
      append(digest(
          "adaptive",
          run_tension_test(
              topology, solid, MechanicsParameters(), t, adaptive, reference_state(topology))));
    }
    for (const bool feeding : { true, false })
    {
      // Dense: the runs that jam (the load path ends early).
      const SolidState dense = uniform_solid_state(topology, 0.96);
      TensionParameters t;
      t.ideal_feeding = feeding;
      t.final_strain  = 0.04;
      append(digest(feeding ? "dense_fed" : "dense_unfed",
                    run_tension_test(topology,
                                     dense,
                                     MechanicsParameters(),
                                     t,
                                     StepParameters(),
                                     reference_state(topology))));
    }
    {
      MechanicsParameters mechanics;
      mechanics.impregnation_factor = 1.0;
      TensionParameters t;
      t.ideal_feeding = false;
      t.pressure      = -120e3;
      t.final_strain  = 0.04;
      t.cavitation    = true;
      append(
          digest("cavitation",
                 run_tension_test(
                     topology, solid, mechanics, t, StepParameters(), reference_state(topology))));
    }
    {
      const Topology small = hottear::micro::testing::random_box_rve(100, 3);
      RveSolidification rve(small, RveSolidificationParameters());
      CoolingParameters cooling;
      cooling.target_solid_fraction = 0.9;
      cool_to_solid_fraction(rve, cooling);
      NetworkState initial = reference_state(small);
      initial.bridged      = rve.bridged();
      TensionParameters t;
      t.final_strain = 0.01;
      append(digest("solidifying",
                    run_tension_test(small,
                                     rve.solid_state(),
                                     MechanicsParameters(),
                                     t,
                                     StepParameters(),
                                     initial,
                                     {},
                                     &rve,
                                     -1.0)));
    }
    return lines;
  }
} // namespace

TEST(EngineReference, TensionRunsAreBitIdenticalToTheStoredReference)
{
  const std::vector<std::string> lines = all_runs();
  if (std::getenv("HOTTEAR_WRITE_ENGINE_REFERENCE"))
  {
    std::ofstream out(reference_file);
    for (const std::string &l : lines)
      out << l << '\n';
    GTEST_SKIP() << "wrote " << reference_file;
  }
  std::ifstream in(reference_file);
  ASSERT_TRUE(in) << "missing " << reference_file;
  std::vector<std::string> stored;
  for (std::string l; std::getline(in, l);)
    stored.push_back(l);
  ASSERT_GT(stored.size(), 100u);
  std::size_t differing = 0;
  for (std::size_t k = 0; k < std::max(lines.size(), stored.size()); ++k)
  {
    const std::string now  = k < lines.size() ? lines[k] : "(none)";
    const std::string then = k < stored.size() ? stored[k] : "(none)";
    if (now != then && ++differing <= 5)
      ADD_FAILURE() << "line " << k + 1 << "\n  reference: " << then << "\n  now:       " << now;
  }
  EXPECT_EQ(differing, 0u) << "of " << stored.size() << " reference lines";
}
