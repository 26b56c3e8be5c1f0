#pragma once

// Line plots of RVE runs: the tension test's stress and suction against
// strain, and the cooling path's cluster statistics and permeability
// against the solid fraction (SVG, and PNG where rsvg-convert is).

#include <micro/mechanics/load_cases.h>
#include <micro/solidification/rve_solidification.h>

#include <vector>

#include <coupling/scene/output_directory.h>

namespace hottear::coupling
{
  /** One tension run's records and its feeding mode, for the plots. */
  struct TensionCurve
  {
    std::vector<micro::TensionRecord> history;
    bool ideal_feeding = true;
  };

  /**
   * Plots of the tension runs (one or, with Load/Feeding = both, ideal and
   * no feeding on one chart): stress_strain.svg, and cavitation_pressure.svg
   * with the suction I/h of the widest film (solid) and the largest
   * suction -p_min (dashed) against strain: a film can cavitate only
   * where the dashed curve is above the solid one. Axes spanning more
   * than three decades are logarithmic. PNGs when possible.
   */
  void
  write_tension_plots(const std::vector<TensionCurve> &runs, OutputDirectory &output);

  /**
   * Plots of the cooling path against the solid fraction: cluster
   * statistics from just below the first bridge on
   * (clusters_solid_fraction.svg) and, when recorded, the
   * permeability (permeability_solid_fraction.svg, logarithmic when it
   * spans decades). PNGs when possible.
   */
  void
  write_solidification_plots(const std::vector<micro::SolidificationRecord> &history,
                             bool with_permeability,
                             unsigned n_grains,
                             OutputDirectory &output);
} // namespace hottear::coupling
