#pragma once

#include <string>
#include <vector>

namespace hottear::coupling
{
  /**
   * Subcommands of the `hottear` driver. Each takes the arguments after its
   * name, returns the process exit code and lets SceneError and the micro
   * and macro input errors escape to main(), which prints them.
   */

  /** `hottear rve SCENE.prm ...`: one standalone RVE (tessellate, solidify, load). */
  int
  run_rve(const std::vector<std::string> &arguments);

  /** `hottear demo [--output DIR]`: the main job on its embedded default scene. */
  int
  run_demo(const std::vector<std::string> &arguments);

  /** `hottear cast SCENE.prm ...`: the casting (macro) model. */
  int
  run_cast(const std::vector<std::string> &arguments);
} // namespace hottear::coupling
