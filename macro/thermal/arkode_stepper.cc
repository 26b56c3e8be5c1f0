#include <deal.II/sundials/n_vector.h>

#include <arkode/arkode_arkstep.h>
#include <sundials/sundials_linearsolver.h>

#include <macro/base/exceptions.h>
#include <macro/thermal/arkode_stepper.h>

#include <algorithm>
#include <vector>
#include <string>

namespace hottear::macro
{
  namespace
  {
    using Vector = ArkodeStepper::Vector;
    using dealii::SUNDIALS::internal::make_nvector_view;
    using dealii::SUNDIALS::internal::unwrap_nvector;
    using dealii::SUNDIALS::internal::unwrap_nvector_const;

    ArkodeStepper &
    stepper_of(void *data)
    {
      return *static_cast<ArkodeStepper *>(data);
    }

    int
    rhs_callback(realtype t, N_Vector y, N_Vector f, void *data)
    {
      return stepper_of(data).get_callbacks().rhs(
          t, *unwrap_nvector_const<Vector>(y), *unwrap_nvector<Vector>(f));
    }

    int
    setup_callback(realtype t,
                   N_Vector y,
                   N_Vector,
                   booleantype jacobian_ok,
                   booleantype *jacobian_updated,
                   realtype gamma,
                   void *data)
    {
      bool updated  = true;
      const int ret = stepper_of(data).get_callbacks().setup(
          t, *unwrap_nvector_const<Vector>(y), gamma, jacobian_ok != 0, updated);
      *jacobian_updated = updated ? SUNTRUE : SUNFALSE;
      return ret;
    }

    /** Never called by our linear solver, required by ARKStepSetPreconditioner's interface. */
    int
    identity_preconditioner(realtype,
                            N_Vector,
                            N_Vector,
                            N_Vector r,
                            N_Vector z,
                            realtype,
                            realtype,
                            int,
                            void *)
    {
      N_VScale(1., r, z);
      return 0;
    }

    void
    error_handler(int code, const char *, const char *function, char *message, void *data)
    {
      if (code < 0)
        stepper_of(data).record_error(code, function, message);
    }

    /**
     * The linear solver ARKode sees: "iterative" (no SUNMatrix), its set-up
     * forwards to ARKode's preconditioner set-up (which carries y, gamma and
     * the Jacobian-still-fine flag to our setup()), its solve calls our
     * solve() with the gamma of the current stage, so that no stale-gamma
     * correction is needed.
     */
    struct LinearSolverContent
    {
      ArkodeStepper *stepper = nullptr;
      void *setup_data       = nullptr;
      SUNPSetupFn setup      = nullptr;
      int last_flag          = 0;
    };

    LinearSolverContent &
    content_of(SUNLinearSolver solver)
    {
      return *static_cast<LinearSolverContent *>(solver->content);
    }

    SUNLinearSolver
    make_linear_solver(ArkodeStepper &stepper, SUNContext context)
    {
      SUNLinearSolver solver = SUNLinSolNewEmpty(context);
      auto *content          = new LinearSolverContent;
      content->stepper       = &stepper;
      solver->content        = content;
      solver->ops->gettype   = [](SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; };
      solver->ops->setatimes = [](SUNLinearSolver, void *, SUNATimesFn) { return 0; };
      solver->ops->setpreconditioner =
          [](SUNLinearSolver s, void *data, SUNPSetupFn setup, SUNPSolveFn)
      {
        content_of(s).setup_data = data;
        content_of(s).setup      = setup;
        return 0;
      };
      solver->ops->setup = [](SUNLinearSolver s, SUNMatrix)
      {
        auto &c     = content_of(s);
        c.last_flag = (c.setup != nullptr) ? c.setup(c.setup_data) : 0;
        return c.last_flag;
      };
      solver->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype)
      {
        auto &c      = content_of(s);
        double gamma = 0.;
        ARKStepGetCurrentGamma(c.stepper->memory(), &gamma);
        const int ret = c.stepper->get_callbacks().solve(
            gamma, *unwrap_nvector_const<Vector>(b), *unwrap_nvector<Vector>(x));
        c.last_flag = ret == 0 ? SUNLS_SUCCESS
                               : (ret > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC);
        return c.last_flag;
      };
      solver->ops->numiters = [](SUNLinearSolver) { return 1; };
      solver->ops->resnorm  = [](SUNLinearSolver) -> realtype { return 0.; };
      solver->ops->lastflag = [](SUNLinearSolver s) -> sunindextype
      { return content_of(s).last_flag; };
      solver->ops->free = [](SUNLinearSolver s)
      {
        delete static_cast<LinearSolverContent *>(s->content);
        s->content = nullptr;
        SUNLinSolFreeEmpty(s);
        return 0;
      };
      return solver;
    }

    void
    check(const int flag, const char *what)
    {
      if (flag < 0)
        throw SolverError(std::string("ARKode set-up failed in ") + what + " (flag " +
                          std::to_string(flag) + ")");
    }
  } // namespace

  ArkodeStepper::ArkodeStepper(const Settings &settings,
                               const Callbacks &callbacks,
                               const MPI_Comm communicator)
      : settings(settings), callbacks(callbacks), communicator(communicator)
  {
    SUNContext ctx = nullptr;
    // As deal.II does: no communicator for MPI_COMM_SELF (SUNDIALS duplicates it).
    MPI_Comm comm = communicator;
    SUNContext_Create(communicator == MPI_COMM_SELF ? nullptr : &comm, &ctx);
    context = ctx;
  }

  ArkodeStepper::~ArkodeStepper()
  {
    if (arkode_memory != nullptr)
      ARKStepFree(&arkode_memory);
    SUNContext ctx = static_cast<SUNContext>(context);
    SUNContext_Free(&ctx);
  }

  void
  ArkodeStepper::record_error(const int code, const char *function, const char *message)
  {
    if (error_message.empty())
      error_message =
          std::string("ARKode error ") + std::to_string(code) + " in " + function + ": " + message;
  }

  void
  ArkodeStepper::interpolate(const double t, Vector &y) const
  {
    auto view      = make_nvector_view(y, static_cast<SUNContext>(context));
    const int flag = ARKStepGetDky(arkode_memory, t, 0, view);
    if (flag < 0)
      throw SolverError(std::string("ARKStepGetDky at t = ") + std::to_string(t) + " s: " +
                        ARKStepGetReturnFlagName(flag));
  }

  ArkodeStepper::Counters
  ArkodeStepper::running_counters() const
  {
    Counters c = last_counters;
    read_counters(c);
    return c;
  }

  void
  ArkodeStepper::read_counters(Counters &c) const
  {
    if (arkode_memory == nullptr)
      return;
    long value = 0, explicit_evaluations = 0;
    ARKStepGetNumSteps(arkode_memory, &value);
    c.steps = value;
    ARKStepGetNumStepAttempts(arkode_memory, &value);
    c.attempts = value;
    ARKStepGetNumErrTestFails(arkode_memory, &value);
    c.error_test_failures = value;
    ARKStepGetNumNonlinSolvIters(arkode_memory, &value);
    c.newton_iterations = value;
    ARKStepGetNumNonlinSolvConvFails(arkode_memory, &value);
    c.newton_failures = value;
    ARKStepGetNumRhsEvals(arkode_memory, &explicit_evaluations, &value);
    c.rhs_evaluations = value;
    ARKStepGetNumLinSolvSetups(arkode_memory, &value);
    c.linear_setups = value;
    ARKStepGetLastStep(arkode_memory, &c.last_step);
  }

  double
  ArkodeStepper::advance(const double t0,
                         const double t1,
                         const double h0,
                         Vector &y,
                         const std::vector<double> &output_times)
  {
    SUNContext ctx = static_cast<SUNContext>(context);
    if (arkode_memory != nullptr)
      ARKStepFree(&arkode_memory);
    last_counters = Counters();
    error_message.clear();

    auto y_view   = make_nvector_view(y, ctx);
    arkode_memory = ARKStepCreate(nullptr, &rhs_callback, t0, y_view, ctx);
    if (arkode_memory == nullptr)
      throw SolverError("ARKStepCreate failed");
    void *mem = arkode_memory;
    check(ARKStepSetErrHandlerFn(mem, &error_handler, this), "ARKStepSetErrHandlerFn");
    check(ARKStepSStolerances(mem, settings.relative_tolerance, settings.absolute_tolerance),
          "ARKStepSStolerances");
    check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
    SUNLinearSolver solver = make_linear_solver(*this, ctx);
    check(ARKStepSetLinearSolver(mem, solver, nullptr), "ARKStepSetLinearSolver");
    check(ARKStepSetPreconditioner(mem, &setup_callback, &identity_preconditioner),
          "ARKStepSetPreconditioner");
    check(ARKStepSetOrder(mem, settings.method_order), "ARKStepSetOrder");
    check(ARKStepSetMaxNonlinIters(mem, settings.maximum_newton_iterations),
          "ARKStepSetMaxNonlinIters");
    check(ARKStepSetPredictorMethod(mem, settings.predictor), "ARKStepSetPredictorMethod");
    if (settings.minimum_step > 0.)
      check(ARKStepSetMinStep(mem, settings.minimum_step), "ARKStepSetMinStep");
    if (settings.fixed_step > 0.)
      check(ARKStepSetFixedStep(mem, settings.fixed_step), "ARKStepSetFixedStep");
    else
      check(ARKStepSetInitStep(mem, h0), "ARKStepSetInitStep");
    check(ARKStepSetStopTime(mem, t1), "ARKStepSetStopTime");

    // One ARKode step per call, so that every accepted step is seen.
    double t = t0, last_h = 0., before_last_h = 0.;
    long n_accepted = 0;
    int flag        = 0;
    auto next_output = std::upper_bound(output_times.begin(), output_times.end(), t0);
    Vector dense;
    decltype(make_nvector_view(dense, ctx)) dense_view;
    if (next_output != output_times.end() && *next_output < t1)
    {
      dense.reinit(y);
      dense_view = make_nvector_view(dense, ctx);
    }
    while (t < t1)
    {
      flag = ARKStepEvolve(mem, t1, y_view, &t, ARK_ONE_STEP);
      if (flag < 0)
        break;
      double h = 0.;
      ARKStepGetLastStep(mem, &h);
      before_last_h = last_h;
      last_h        = h;
      ++n_accepted;
      if (callbacks.accepted_step)
        callbacks.accepted_step(t, h, y);
      for (; next_output != output_times.end() && *next_output <= t && *next_output < t1;
           ++next_output)
        if (callbacks.output)
        {
          const int dky = ARKStepGetDky(mem, *next_output, 0, dense_view);
          if (dky < 0)
          {
            flag = dky;
            record_error(dky, "ARKStepGetDky", "dense output failed");
            break;
          }
          callbacks.output(*next_output, dense);
        }
      if (flag < 0 || flag == ARK_TSTOP_RETURN)
        break;
      // ARKode's mxstep counts the steps of one ARKStepEvolve call, one here.
      if (n_accepted >= settings.maximum_steps)
      {
        flag = ARK_TOO_MUCH_WORK;
        record_error(flag,
                     "ARKStepEvolve",
                     ("At t = " + std::to_string(t) + ", mxstep = " +
                      std::to_string(settings.maximum_steps) +
                      " steps taken before reaching the end of the macro step")
                         .c_str());
        break;
      }
    }
    read_counters(last_counters);
    last_counters.time_reached = t;
    last_counters.flag         = flag;
    ARKStepFree(&arkode_memory);
    arkode_memory = nullptr;
    SUNLinSolFree(solver);
    if (flag < 0)
      throw SolverError(error_message.empty() ? std::string("ARKode returned ") +
                                                    ARKStepGetReturnFlagName(flag)
                                              : error_message);
    // The last step was cut to land on t1: start the next integration with
    // the step before it (or h0 if t1 was reached in one step).
    return n_accepted >= 2 ? std::max(before_last_h, last_h) : std::max(h0, last_h);
  }
} // namespace hottear::macro
