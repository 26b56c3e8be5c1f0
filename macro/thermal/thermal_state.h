#pragma once

#include <deal.II/lac/trilinos_vector.h>

#include <macro/thermal/solver_statistics.h>

#include <iosfwd>
#include <vector>

namespace hottear::macro
{
  /**
   * Everything that determines the future of a ThermalModel at a macro-step
   * boundary: restoring it and advancing again repeats the same steps bit
   * for bit (docs/macro.md, "Step by step"). A value: copy it to keep a
   * state (save_state()), assign it back (restore_state()), or write this
   * rank's part to a binary stream for a checkpoint (write()/read()).
   *
   * The partition is that of the model's DoFHandler: a state can only be
   * restored into a model on the same mesh and the same number of ranks.
   */
  struct ThermalState
  {
    /** s */
    double time = 0.;
    /** s: the first step ARKode tries after the fresh start at @p time. */
    double next_step = 0.;
    /**
     * Nodal enthalpy divided by the alloy's rho c ("enthalpy temperature",
     * K), locally owned dofs, no ghosts.
     */
    dealii::TrilinosWrappers::MPI::Vector enthalpy;
    /**
     * Heat that entered the domain since t = 0 (J; J/m in 2-D). Not a mesh
     * unknown: its own block, the same value on every rank.
     */
    double heat_received = 0.;
    /** Solidification history per owned dof: liquidus and solidus crossing times (s, -1 = not yet). */
    dealii::TrilinosWrappers::MPI::Vector liquidus_time, solidus_time;
    /**
     * Per solid fraction registered with ThermalModel::track_solid_fraction(),
     * per owned dof: the time g_s first reached it (s, -1 = not yet).
     */
    std::vector<dealii::TrilinosWrappers::MPI::Vector> fraction_time;
    /**
     * Per window registered with ThermalModel::track_solid_fraction_window(),
     * per owned dof: the time spent with g_s in it since t = 0 (s).
     */
    std::vector<dealii::TrilinosWrappers::MPI::Vector> window_time;
    /** Counters summed over every macro step since t = 0 (wall time excluded from equality). */
    SolverStatistics statistics;

    /** This rank's part, binary (exact doubles). */
    void
    write(std::ostream &out) const;
    /**
     * Reads what write() wrote into vectors already sized to the model's
     * partition (and as many tracked fractions and windows); throws
     * SolverError if the sizes or the format do not match.
     */
    void
    read(std::istream &in);
  };
} // namespace hottear::macro
