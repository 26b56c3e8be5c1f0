#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <string>
#include <vector>

namespace hottear::macro
{
  /**
   * A fresh SUNDIALS ARKStep (DIRK) integration of y' = f(t, y) from t0 to
   * exactly t1 (ARKode's stop time), one ARKode step at a time, driven
   * directly through the ARKStep C interface (deal.II 9.4's wrapper cannot
   * stop at an intermediate time without stepping past it, never sets a
   * minimum step, and hides the per-step control). Every advance() creates
   * a new ARKStep memory: nothing of one integration survives into the next,
   * so a redo from the same (t0, h0, y0) repeats the same steps bit for bit.
   *
   * The Newton systems (I - gamma J) x = r are the caller's: setup() is
   * called when ARKode asks for a new linearization (with its "Jacobian
   * still fine" flag), solve() with the gamma of the current stage; a
   * callback returns 0 on success, > 0 for a recoverable failure (ARKode
   * retries with a smaller step) and < 0 to stop.
   */
  class ArkodeStepper
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    struct Settings
    {
      double relative_tolerance             = 1e-5;
      /** in the unit of y (K) */
      double absolute_tolerance             = 1e-3;
      unsigned int method_order             = 3;
      long maximum_steps                    = 100000;
      unsigned int maximum_newton_iterations = 10;
      /** ARKStepSetPredictorMethod: 0 trivial, 1 maximum order, 2 variable order, 3 cutoff order */
      int predictor = 2;
      /** s; 0 = adaptive */
      double fixed_step = 0.;
      /** s; ARKStepSetMinStep (> 0) */
      double minimum_step = 0.;
    };

    struct Callbacks
    {
      std::function<int(const double t, const Vector &y, Vector &f)> rhs;
      /**
       * New linearization at (t, y) for @p gamma; @p jacobian_ok: ARKode
       * judges the Jacobian data of the last set-up still usable; set
       * @p jacobian_updated when it was recomputed.
       */
      std::function<int(const double t,
                        const Vector &y,
                        const double gamma,
                        const bool jacobian_ok,
                        bool &jacobian_updated)>
          setup;
      /** x = (I - gamma J)^{-1} r with the current stage's @p gamma. */
      std::function<int(const double gamma, const Vector &r, Vector &x)> solve;
      /** After every accepted step ending at @p t (step @p h); @p y is the solution there. */
      std::function<void(const double t, const double h, const Vector &y)> accepted_step;
      /**
       * At each requested output time inside (t0, t1), after the accepted
       * step that passed it: ARKode's dense output @p y there (it does not
       * change the integration).
       */
      std::function<void(const double t, const Vector &y)> output;
    };

    /** SUNDIALS counters of one advance(). */
    struct Counters
    {
      long steps = 0, attempts = 0, error_test_failures = 0, newton_iterations = 0,
           newton_failures = 0, rhs_evaluations = 0, linear_setups = 0;
      double last_step = 0.;
      /** Where the integration stood (s): t1 on success. */
      double time_reached = 0.;
      /** ARKStepEvolve's last return flag (< 0: the failure). */
      int flag = 0;
    };

    ArkodeStepper(const Settings &settings, const Callbacks &callbacks, const MPI_Comm communicator);
    ~ArkodeStepper();
    ArkodeStepper(const ArkodeStepper &) = delete;
    ArkodeStepper &
    operator=(const ArkodeStepper &) = delete;

    /**
     * Integrates @p y (on input at @p t0, on output at @p t1) with first step
     * @p h0. Returns the step to start the next integration with (the last
     * step before the one cut to land on t1). Throws SolverError with
     * ARKode's message; @p y is then unspecified.
     */
    double
    advance(const double t0,
            const double t1,
            const double h0,
            Vector &y,
            const std::vector<double> &output_times = {});

    /**
     * ARKode's dense output at @p t within the last accepted step (inside
     * the accepted_step callback): @p y (laid out like the state) is set to
     * the interpolant there. Does not change the integration. Throws
     * SolverError if ARKode refuses @p t.
     */
    void
    interpolate(const double t, Vector &y) const;

    /** The counters of the running integration (inside callbacks). */
    Counters
    running_counters() const;

    /** Counters of the last advance() (also after a failure). */
    const Counters &
    counters() const
    {
      return last_counters;
    }

    /** Internal (ARKode error handler). */
    void
    record_error(const int code, const char *function, const char *message);
    /** Internal: the memory of the running integration (for the current gamma). */
    void *
    memory() const
    {
      return arkode_memory;
    }
    const Callbacks &
    get_callbacks() const
    {
      return callbacks;
    }

  private:
    void
    read_counters(Counters &c) const;

    Settings settings;
    Callbacks callbacks;
    MPI_Comm communicator;
    void *context        = nullptr;
    void *arkode_memory  = nullptr;
    Counters last_counters;
    std::string error_message;
  };
} // namespace hottear::macro
