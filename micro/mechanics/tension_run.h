#pragma once

#include <micro/mechanics/load_cases.h>

#include <functional>
#include <limits>
#include <vector>

namespace hottear::micro
{
  /**
   * The stepping loop of the tension test (run_tension_test): advances the
   * grain positions between solves, locates closure events, applies the
   * coalescence rule, nucleates pores, checks the balances, the sliding
   * limit and tearing, and keeps the history. One object per run; the
   * references must outlive it. The rules are documented in
   * docs/theory.md section 7.
   */
  class TensionRun
  {
  public:
    /** Makes a history row of the current state (the caller's stress definitions). */
    using RecordMaker = std::function<TensionRecord(const NetworkSystem &system,
                                                    const NetworkState &state,
                                                    const NetworkSolution &solution,
                                                    double time,
                                                    unsigned n_steps)>;

    TensionRun(const Topology &topology,
               const SolidState &solid,
               const MechanicsParameters &mechanics,
               const TensionParameters &tension,
               const StepParameters &steps,
               const NetworkState &initial,
               const BoundaryConditions &conditions,
               const std::function<void(const TensionRecord &)> &on_step,
               RveSolidification *solidifying,
               double cooling_rate,
               RecordMaker make_record);

    /** Runs to the final strain or to the end of the load path. */
    TensionResult
    run();

  private:
    /** What one trial step of length dt gives. */
    struct Trial
    {
      NetworkState next;
      /** Half-widths at the trial's end (current solid), m. */
      std::vector<double> h;
      /** Adaptive control's error estimate (Heun). */
      double error = 0;
    };
    enum class Verdict
    {
      accept,
      reject,
      locate,
      /** Held films were pressed: they become contacts, the step restarts. */
      press
    };

    void
    solve_at(const NetworkState &s, NetworkSolution &into);
    void
    nucleate(NetworkSolution &s);
    double
    pore_area(const NetworkSolution &s) const;
    void
    record();
    /** Closing rates of the films at the step's start (mechanical and thermal), m/s. */
    std::vector<double>
    closing_rates() const;
    /** The step the predicted rates allow (closure bound, events), s. */
    double
    step_bound(double dt, const std::vector<double> &rate) const;
    void
    evaluate(double dt, Trial &trial);
    /** A closure event's bracket: step lengths and closure margins (Illinois). */
    struct Bracket
    {
      double lo = 0, hi = std::numeric_limits<double>::infinity(), F_lo = 0, F_hi = 0;
      /** F at both ends before any Illinois halving, and the trials there. */
      double true_F_lo = 0, true_F_hi = 0;
      Trial lo_trial, hi_trial;
      /** Which end the last trial replaced (-1 lo, +1 hi, 0 none). */
      int last = 0;
    };
    /**
     * Judges a trial; on reject or locate, sets @p dt to the next trial's
     * length; on accept, @p trial and @p dt are the step to take.
     */
    Verdict
    judge(Trial &trial, double &dt, Bracket &bracket);
    /**
     * min (h - d/2 (1 + tol/2)) over the films not yet at d/2 at the
     * step's start (+infinity without any), m.
     */
    double
    closure_margin(const std::vector<double> &h) const;
    /** Bridges or holds the films that arrived at d/2, commits the state. */
    void
    accept(double dt, Trial &trial);
    void
    solidify(double dt);
    /** Sliding limit and tearing after the step's solve. */
    void
    check_load_path();
    bool
    is_open(unsigned c) const;
    /**
     * One step from dt on: trials until one is accepted, the coalescence
     * rule, the sliding checks, the solve of the new state; returns the
     * step length taken, s.
     */
    double
    take_step(double dt);
    /** Largest (p_c - p) / |p_c| over the liquid films of @p s (< 0: none cavitates). */
    double
    worst_deficit(const NetworkSolution &s) const;
    /** What take_step() changes, to undo a step that overshot a nucleation. */
    struct Snapshot
    {
      NetworkState state;
      NetworkSolution solution;
      double t = 0, dt_next = 0;
      unsigned n_steps       = 0;
      std::size_t n_closures = 0, n_held = 0, n_slid = 0;
      double max_film_loss = 0, max_closure_error = 0;
      std::vector<char> held, slid;
    };
    Snapshot
    snapshot() const;
    void
    restore(const Snapshot &s);

    const Topology &topology;
    const MechanicsParameters &mechanics;
    const TensionParameters &tension;
    const StepParameters &steps;
    const BoundaryConditions &conditions;
    const std::function<void(const TensionRecord &)> &on_step;
    RveSolidification *solidifying;
    double cooling_rate;
    RecordMaker make_record;

    NetworkSystem system;
    TensionResult result;
    NetworkState &state;
    NetworkSolution solution, second;
    std::vector<double> shrinkage;
    /** Per channel: Delta T_b of its boundary (0: attractive), K. */
    std::vector<double> undercooling;
    /** Per channel: a repulsive film held at d/2 (a rigid contact: bridged in the state). */
    std::vector<char> held;
    /** Held films the last judged trial pressed below d/2. */
    std::vector<unsigned> pressed;
    /** Per channel: its faces slid past each other (recorded in result.slid_faces). */
    std::vector<char> slid;
    double t = 0, t_final, dt_max, closed, v_pull;
    /** Step control's next trial length, and the length of the last step taken, s. */
    double dt_next = 0, last_step = 0;
    /** Films at most this wide at the accepted trial's end arrive at d/2 (judge()), m. */
    double arrival       = 0;
    double pore_supplied = 0, last_pore_supply = 0;
  };
} // namespace hottear::micro
