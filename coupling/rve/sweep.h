#pragma once

// Sweeps of `hottear rve`: the cartesian product of lists of solid
// fractions, seeds, feeding modes, strain rates, pressures and numbers of
// grains (subsection Sweep), each case a complete single run in
// case_NNN/, run on a pool of threads; then sweep_cases.csv and, per
// combination without the seed, mean and 95 % confidence interval over
// the seeds (sweep_summary.csv/.json, sweep_*.svg).

#include <functional>
#include <string>

#include <coupling/scene/scene_io.h>

namespace dealii
{
  class ParameterHandler;
}

namespace hottear::coupling
{
  /** Declares subsection Sweep (called by declare_rve_parameters). */
  void
  declare_sweep_parameters(dealii::ParameterHandler &prm);

  /** Does the scene in @p prm list at least one sweep value? */
  bool
  sweep_requested(dealii::ParameterHandler &prm);

  /**
   * One single-case run: the scene in @p prm (a fresh ParameterHandler
   * with every RVE entry declared), the command line, and the name of the
   * scene in messages. Returns the exit code. Writes only to the
   * scene's Output directory.
   */
  using SingleRun =
      std::function<int(dealii::ParameterHandler &prm, const CommandLine &, const std::string &)>;

  /**
   * Checks every case of the sweep in @p prm (read from the scene of
   * @p command_line) before anything is written, then runs them with
   * @p run_case and writes the tables and plots. Throws SceneError for bad
   * sweep entries, naming the entry and the scene. Returns the exit code
   * (1 if a case failed; its row says why).
   */
  int
  run_sweep(dealii::ParameterHandler &prm,
            const CommandLine &command_line,
            const SingleRun &run_case);
} // namespace hottear::coupling
