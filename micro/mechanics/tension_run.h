#pragma once

#include <micro/mechanics/load_cases.h>

#include <functional>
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
      locate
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
    /** Judges a trial; on reject or locate, sets @p dt to the next trial's length. */
    Verdict
    judge(const Trial &trial,
          double &dt,
          std::vector<double> &h_lo,
          std::vector<double> &h_hi,
          double &lo,
          double &hi);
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
    /** Per channel: a repulsive film held at d/2. */
    std::vector<char> held;
    double t = 0, t_final, dt_max, closed, v_pull;
    double pore_supplied = 0, last_pore_supply = 0;
  };
} // namespace hottear::micro
