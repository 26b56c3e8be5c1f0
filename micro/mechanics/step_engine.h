#pragma once

#include <micro/coalescence/coalescence.h>
#include <micro/mechanics/load_case.h>
#include <micro/mechanics/step_parameters.h>
#include <micro/mechanics/step_record.h>
#include <micro/solidification/rve_solidification.h>

#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace hottear::micro
{
  /** What the engine does besides the load: pores, coalescence, solidification, observers. */
  struct EngineOptions
  {
    /**
     * Pore nucleation (spec section 6): after each accepted step, the liquid
     * channel furthest below its cavitation pressure p_gas - I/h becomes a
     * pore, until none is below (TensionParameters::cavitation).
     */
    bool cavitation = false;
    /**
     * Grain-boundary data of the coalescence rule for films pressed to d/2
     * (TensionParameters::coalescence); a solidifying run takes the
     * solidification's parameters instead.
     */
    CoalescenceParameters coalescence;
    /**
     * The RVE keeps solidifying during the load (not owned; it must
     * outlive the engine, and its state is part of the engine's snapshot).
     */
    RveSolidification *solidifying = nullptr;
    /** Cooling rate of a solidifying RVE, K/s (< 0); StepEngine::set_cooling_rate changes it. */
    double cooling_rate = 0;
    /**
     * Keep only the last this many records in the history (0: all). A
     * component advanced thousands of steps (GranularRve) needs only the last.
     */
    std::size_t history_limit = 0;
    /** Sees every record as it is made; optional. */
    std::function<void(const StepRecord &)> on_step;
    /** Sees the state with every record (pictures); optional. */
    std::function<void(const EngineStep &)> observer;
  };

  /**
   * Everything the engine changes as it steps: what a snapshot copies, a
   * checkpoint must save and a restore sets back (besides the solidifying
   * RVE's own state, EngineOptions::solidifying). The rest of the engine
   * (topology, parameters, load case, the NetworkSystem's layout and
   * factorization) is either fixed or rebuilt from this.
   */
  struct EngineState
  {
    /**
     * The run so far: history, events (closures, held films, slid faces,
     * pores), counters, status. Its final_state is the network's state
     * (displacements, bridges, pores): the engine steps it in place.
     */
    RunResult result;
    /** The solve at the current state (the next step's rates start from it). */
    NetworkSolution solution;
    /** Time, s; step control's next trial length and the last step taken, s. */
    double t = 0, dt_next = 0, last_step = 0;
    /** Gas area pushed into the network by the pores so far, m^2; pore supply rate at the last
     * record, m^2/s. */
    double pore_supplied = 0, last_pore_supply = 0;
    /** Shrinkage velocities beta v* of a solidifying RVE (empty: none), m/s. */
    std::vector<double> shrinkage;
    /** Per channel: a repulsive film held at d/2 (a rigid contact while bridged in the state). */
    std::vector<char> held;
    /** Per channel: its faces slid past each other (recorded in result.slid_faces). */
    std::vector<char> slid;
    /**
     * The RVE's resistance at the start, dissipation / V^2 (W/m over
     * (m/s)^2): the reference of the jamming test.
     */
    double initial_resistance = 0;
    /** The initial solve, nucleation and record were done (StepEngine::start). */
    bool started = false;
  };

  /**
   * The stepping engine of every load case: advances the grain positions
   * between solves (Euler or Heun), controls the step (fixed, closure,
   * adaptive), locates closure and pore-nucleation events, applies the
   * coalescence rule, solidifies during the load, checks the balances, the
   * sliding limit and tearing, and keeps the history. The load case
   * (LoadCase) only supplies the boundary conditions, its scales, its end
   * and its record columns. The rules and their measured consequences:
   * docs/theory.md section 7.
   *
   * The topology and the load case must outlive the engine (the
   * parameters are copied).
   */
  class StepEngine
  {
  public:
    StepEngine(const Topology &topology,
               const SolidState &solid,
               const MechanicsParameters &mechanics,
               const StepParameters &steps,
               const LoadCase &load,
               const NetworkState &initial,
               EngineOptions options = {});
    StepEngine(const StepEngine &) = delete;
    StepEngine &
    operator=(const StepEngine &) = delete;

    /**
     * The initial state: films at d/2 follow the coalescence rule, the
     * first solve, nucleation, record 0. Done by the first advance_to() if
     * not called; returns the status (completed: the run can go on).
     */
    RunStatus
    start();

    /**
     * Advances to time @p t_end (s), sub-stepping with the step control;
     * the last step is shortened to land exactly on @p t_end, and the step
     * control's proposal is carried to the next call. Returns completed
     * when t_end was reached, otherwise why the run ended (locked, torn,
     * ...; then the state is that of the last accepted step and further
     * calls return the same status). Throws MechanicsError (with the step
     * and strain) when a solve fails or a step cannot be found.
     *
     * Advancing in pieces lands on every piece's end, which the straight
     * run does not: the step sequences, hence the rounding (and with closure
     * or adaptive control the discretisation), differ. The results agree
     * bitwise when every piece end is a step end of the straight run too
     * (fixed steps on exactly representable times), to the step control's
     * accuracy otherwise (docs/theory.md section 7, "The stepping engine").
     */
    RunStatus
    advance_to(double t_end);

    /** start(), advance_to(LoadCase::end_time()), the timings: the whole run. */
    RunResult
    run();

    /** The run ended before its end (result().ended_early). */
    bool
    ended() const
    {
      return s.result.ended_early;
    }

    /** Time, s. */
    double
    time() const
    {
      return s.t;
    }

    /** The run so far (history, events, status; final_state is the current state). */
    const RunResult &
    result() const
    {
      return s.result;
    }

    /** The solve at the current state. */
    const NetworkSolution &
    solution() const
    {
      return s.solution;
    }

    /** The network system (solid faces, statistics). */
    const NetworkSystem &
    network_system() const
    {
      return system;
    }

    /** Everything the engine changes (what a checkpoint saves; see EngineState). */
    const EngineState &
    engine_state() const
    {
      return s;
    }

    /** Cooling rate of a solidifying RVE from now on, K/s (< 0). */
    void
    set_cooling_rate(double rate);

    /** A copy of everything the engine changes (and of the solidifying RVE). */
    struct Snapshot
    {
      EngineState state;
      std::optional<RveSolidification> solidification;
    };

    /**
     * The current state. It also makes the next solve forget the solver's
     * history (NetworkSystem::forget_history), as restore() does: a run
     * restored to a snapshot repeats bitwise what followed the snapshot.
     */
    Snapshot
    snapshot();

    /**
     * Back to @p snapshot (a rejected macro step, or a loaded checkpoint
     * built from EngineState and the solidification's state).
     */
    void
    restore(const Snapshot &snapshot);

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

    double
    strain() const
    {
      return load.strain(s.t);
    }
    /**
     * Solves @p network at @p time into @p into and checks the balances. A
     * sealed pocket that must grow cavitates (a pore at p_c in its widest
     * film; persistent when @p network is the engine's state) and is solved
     * again; one that must shrink locks the RVE; other failures end the run
     * as unbalanced.
     */
    void
    solve_at(const NetworkState &network, NetworkSolution &into, double time);
    /** The film of the growing sealed pocket of @p solved that cavitates first, or invalid_index. */
    unsigned
    cavitating_pocket_film(const NetworkState &network, const NetworkSolution &solved) const;
    void
    nucleate(NetworkSolution &solved);
    double
    pore_area(const NetworkSolution &solved) const;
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
    /** Tearing (pores linking LoadCase::tear_sides) and jamming after the step's record. */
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
    /** Largest (p_c - p) / |p_c| over the liquid films of @p solved (< 0: none cavitates). */
    double
    worst_deficit(const NetworkSolution &solved) const;
    /** What take_step() changes, to undo a step that overshot a nucleation. */
    struct Undo
    {
      NetworkState state;
      NetworkSolution solution;
      double t = 0, dt_next = 0;
      unsigned n_steps       = 0;
      std::size_t n_closures = 0, n_held = 0, n_slid = 0;
      double max_film_loss = 0, max_closure_error = 0;
      std::vector<char> held, slid;
    };
    Undo
    undo_point() const;
    void
    undo(const Undo &u);
    /** Ends the run early with @p status and @p reason. */
    void
    end(RunStatus status, const std::string &reason);

    const Topology &topology;
    const MechanicsParameters mechanics;
    const StepParameters steps;
    const LoadCase &load;
    EngineOptions options;

    NetworkSystem system;
    EngineState s;
    /** The network state: s.result.final_state. */
    NetworkState &state;
    /** The Heun corrector's solve (scratch). */
    NetworkSolution second;
    /** Per channel: Delta T_b of its boundary (0: attractive), K. */
    std::vector<double> undercooling;
    /** Held films the last judged trial pressed below d/2 (scratch). */
    std::vector<unsigned> pressed;
    double closed, v_pull;
    /** Largest step, s (max_strain_increment over the load's strain rate; this advance). */
    double dt_max = 0;
    /** Step underflow below this length, s (this advance). */
    double dt_min = 0;
    /** Films at most this wide at the accepted trial's end arrive at d/2 (judge()), m. */
    double arrival = 0;
    /** The end of this advance_to and the step that reaches it from the current step's start, s. */
    double landing_time = 0, landing_step = -1;
  };
} // namespace hottear::micro
