#pragma once

#include <coupling/rve/rve_scene.h>
#include <coupling/scene/output_directory.h>

#include <string>
#include <utility>
#include <vector>

namespace hottear::coupling
{
  /**
   * Load/Case = macro (docs/user-guide.md, "The RVE under a macroscopic
   * load"): a micro::GranularRve built from the scene (or continued from
   * Load/Initial state) advanced in macroscopic steps of Load/Macro strain
   * increment to Load/Final strain; writes history.csv (one row per step)
   * and the state file; returns the summary.json fields. A state file that
   * cannot be read throws SceneError naming the entry, the file and what is
   * wrong.
   */
  std::vector<std::pair<std::string, std::string>>
  run_macro(const RveScene &scene, OutputDirectory &output);
} // namespace hottear::coupling
