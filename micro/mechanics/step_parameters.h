#pragma once

namespace hottear::micro
{
  /**
   * How the stepping engine (StepEngine) advances the grains: the time
   * scheme, the step control and the tolerances of its events and checks
   * (docs/theory.md section 7).
   */
  /** How grain positions advance between solves. */
  enum class TimeScheme
  {
    /** u += dt V(u): one solve per step. */
    forward_euler,
    /** Heun's explicit trapezoidal rule: two solves per step, second order. */
    heun
  };

  /** How the step length is chosen. */
  enum class StepControl
  {
    /** Constant strain increment (shortened only to land on closure events). */
    fixed,
    /** No closing film loses more than closure_fraction of its half-width per step. */
    closure,
    /** Error-controlled (Heun + embedded Euler), relative to the film widths; closure bound as a
       guard. */
    adaptive
  };

  struct StepParameters
  {
    /** Heun + closure 0.3: the best error per run time measured (docs/benchmarks.md). */
    TimeScheme scheme   = TimeScheme::heun;
    StepControl control = StepControl::closure;
    /** Largest strain increment per step (the step of `fixed`). */
    double max_strain_increment = 1e-3;
    /** Largest relative closure of a film per step (closure; guard of adaptive). */
    double closure_fraction = 0.3;
    /** Relative local error per step of the film half-widths (adaptive). */
    double tolerance = 1e-2;
    /** Give up after this many steps. */
    unsigned max_steps = 1000000;
    /**
     * Relative tolerance of the closure events: a film bridges (or is held)
     * when its half-width lies within d/2 (1 +- closure_tolerance); a step
     * that would take a film further below d/2 is shortened to the event.
     */
    double closure_tolerance = 1e-7;
    /**
     * Pore nucleation events (cavitating runs): a step that takes a film's
     * pressure below its p_c by more than this fraction of |p_c| is undone
     * and shortened to the nucleation.
     */
    double nucleation_tolerance = 1e-6;
    /** Largest relative mass or force imbalance of any row accepted after a solve. */
    double balance_tolerance = 1e-10;
    /**
     * Jamming (docs/theory.md section 7, "Tearing and jamming"): the run
     * ends as locked when the RVE's resistance, its dissipation over the
     * square of the load's velocity scale (frame-invariant), exceeds this
     * multiple of its initial value: films between grains that (nearly)
     * span the RVE are squeezed to d/2 and the rigid grains would have to
     * deform. 0: never.
     */
    double lock_resistance_ratio = 1e6;
    /**
     * Tearing by runaway (docs/theory.md section 7): an RVE holding pores
     * is torn when two grains move apart or slide across a liquid film
     * faster than this multiple of the load's velocity scale (relative
     * velocities: no frame changes the verdict), unless the jamming test
     * ended it first. 0: never.
     */
    double tear_velocity_ratio = 100;
  };
} // namespace hottear::micro
