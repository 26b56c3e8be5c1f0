#pragma once

#include <micro/mechanics/network_system.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace hottear::micro
{
  struct StepRecord;

  /**
   * What an observer of a run sees at the start (step 0) and after every
   * accepted step. The references live only during the call.
   */
  struct EngineStep
  {
    /** Accepted steps so far (0: the initial state). */
    unsigned step;
    double strain;
    const NetworkState &state;
    const NetworkSolution &solution;
    /** The solid fractions in use (they change when the RVE solidifies during the load). */
    const SolidState &solid;
    const StepRecord &record;
  };

  /** The name the tension test's code used. */
  using TensionStep = EngineStep;

  /** How a run (StepEngine) ended. */
  enum class RunStatus
  {
    /** The final strain (or the end time of StepEngine::advance_to) was reached. */
    completed,
    /** A rigid cluster spans sides with different imposed velocities. */
    locked,
    /** The load path no longer resists the imposed motion (StepParameters::tear_velocity_ratio). */
    torn,
    /** Faces slid past each other: the channel list would need revising. */
    neighbours_changed,
    /** The balances of a solve could not be restored to StepParameters::balance_tolerance. */
    unbalanced,
    /** StepParameters::max_steps was reached. */
    step_limit
  };

  /** "completed", "locked", "torn", "neighbours changed", "unbalanced", "step limit". */
  const char *
  status_name(RunStatus status);

  /** The name the tension test's code used. */
  using TensionStatus = RunStatus;

  /**
   * One row of history.csv: the load case fills the load's columns
   * (LoadCase::record: time, strain, stresses, side lengths) and the
   * network's; the engine adds its own (n_held, n_bridges net of held
   * films, n_slid_faces, pore_area, temperature).
   */
  struct StepRecord
  {
    double time   = 0;
    double strain = 0;
    /**
     * Total stress (docs/theory.md section 7, "Stresses"), Pa, positive in
     * tension: the force applied through a side per unit of its current
     * length (right_length), grains (the constraint reaction) and liquid
     * (the films and gaps beside the side) together. xx on the pulled
     * (right) side, the work-conjugate of the imposed pull:
     * (stress_xx + P_0) right_length V_pull = dissipation.
     */
    double stress_xx = 0;
    /** Minus the total Y force on the bottom side per unit of its current length, Pa. */
    double stress_yy = 0;
    /**
     * Shear traction on the sides, Pa: zero, since no side imposes a
     * tangential motion (the symmetry planes let their grains slide).
     */
    double stress_xy = 0;
    /**
     * Terzaghi effective stress sigma' = sigma + P_0 I, Pa: what the solid
     * skeleton carries beyond the hydrostatic pressure P_0; unchanged by a
     * uniform shift of P_0; effective_stress_xx right_length V_pull = dissipation.
     */
    double effective_stress_xx = 0, effective_stress_yy = 0, effective_stress_xy = 0;
    /**
     * Current lengths of the right and bottom sides the stresses are per,
     * m: their boundary faces and the gaps between them
     * (NetworkSolution::side_length).
     */
    double right_length = 0, bottom_length = 0;
    unsigned n_clusters = 0;
    /** Solid bridges (held repulsive films not counted). */
    unsigned n_bridges = 0;
    /** Repulsive films held at d/2 as contacts (rigid, like bridges, but liquid). */
    unsigned n_held = 0;
    /** Channels whose faces no longer overlap (slid past their own length). */
    unsigned n_slid_faces = 0;
    unsigned n_steps      = 0;
    double min_pressure = 0, max_pressure = 0;
    /** Cavitation pressure p_gas - I/h of the widest liquid film (pc_max), Pa. */
    double widest_cavitation_pressure = 0;
    /** Liquid channels whose mean pressure is below their cavitation pressure. */
    unsigned n_cavitating = 0;
    /** Channels holding a pore. */
    unsigned n_pores = 0;
    /**
     * Gas area of the pores, m^2 per unit depth: their channels (h (L_a +
     * L_b) each) plus the liquid they pushed into the network since they
     * nucleated (NetworkSolution::pore_supply integrated over time).
     */
    double pore_area = 0;
    /** Dissipation rate, W/m. */
    double dissipation = 0;
    /** Liquid area sum 2 h L over liquid channels (not bridges, not pores), m^2 per unit depth. */
    double liquid_area = 0;
    /** Liquid fed through the boundary per unit time, m^2/s. */
    double feeding_rate   = 0;
    double backward_error = 0;
    double mass_imbalance = 0, force_imbalance = 0;
    /** Mean solid fraction of the RVE. */
    double solid_fraction = 0;
    /** Temperature of a solidifying RVE, K (NaN at a frozen structure). */
    double temperature = std::numeric_limits<double>::quiet_NaN();
  };

  /** The name the tension test's code used. */
  using TensionRecord = StepRecord;

  /** Everything a run (StepEngine) reports: its history, its events, how it ended. */
  struct RunResult
  {
    std::vector<StepRecord> history;
    NetworkState final_state;
    NetworkSolution final_solution;
    /** The load path ended before the final strain (locked RVE, neighbours changed). */
    bool ended_early = false;
    /** Why it ended early, empty otherwise. */
    std::string end_reason;
    RunStatus status = RunStatus::completed;
    /** Strain at which the RVE tore (status torn), NaN otherwise. */
    double torn_strain = std::numeric_limits<double>::quiet_NaN();
    /**
     * Steps taken, rejected (interpenetration, closure bound, error) and
     * shortened to locate a closure event; solves.
     */
    unsigned n_steps = 0, n_rejected = 0, n_located = 0, n_solves = 0;
    /** Strain at which each bridge formed, in order. */
    std::vector<std::pair<unsigned, double>> closures;
    /** Repulsive films that reached d/2 and are held there (channel, strain), in order. */
    std::vector<std::pair<unsigned, double>> held;
    /** Largest |h - d/2| / (d/2) of a film when it bridged or was held. */
    double max_closure_error = 0;
    /** Largest fraction of its half-width a liquid film lost in an accepted step. */
    double max_film_loss = 0;
    /**
     * Channels whose faces slid past each other (no overlap left: the
     * trigger of a neighbour revision), with the strain, in order.
     */
    std::vector<std::pair<unsigned, double>> slid_faces;
    /** Channel and strain of each pore nucleation, in order. */
    std::vector<std::pair<unsigned, double>> pores;
    double wall_seconds     = 0;
    double assembly_seconds = 0;
    SolverStatistics solver;
  };

  /** The name the tension test's code used. */
  using TensionResult = RunResult;
} // namespace hottear::micro
