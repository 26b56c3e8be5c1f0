#pragma once

#include <micro/rve/granular_rve.h>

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
  /**
   * The GranularRve an RVE scene describes (the same for `hottear rve`'s
   * Load/Case = macro and the coupled casting's Coupling/RVE = granular):
   * its random nuclei (seed included), mechanics, micro steps, feeding
   * (Load/Feeding = ideal: drained), supply rule, pore nucleation and
   * solidification (Model = uniform: frozen at Solid fraction; otherwise
   * solidified to Solid fraction as target, with the scene's cooling rate
   * and Solidify during load). The caller may change any field.
   */
  micro::GranularRveParameters
  granular_rve_parameters(const RveScene &scene);

  std::vector<std::pair<std::string, std::string>>
  run_macro(const RveScene &scene, OutputDirectory &output);
} // namespace hottear::coupling
