#pragma once

#include <string>

namespace hottear::macro
{
  /**
   * Counters of the time integration up to one output step: SUNDIALS ARKode
   * counters plus the model's own (Jacobian set-ups, linear solves and their
   * iterations). Cumulative since t = 0.
   */
  struct SolverStatistics
  {
    double time                           = 0.;
    double last_step                      = 0.;
    long n_steps                          = 0;
    long n_step_attempts                  = 0;
    long n_error_test_failures            = 0;
    long n_nonlinear_iterations           = 0;
    long n_nonlinear_convergence_failures = 0;
    long n_rhs_evaluations                = 0;
    long n_jacobian_setups                = 0;
    long n_linear_solves                  = 0;
    long n_linear_iterations              = 0;
    long n_recoverable_failures           = 0;
    double wall_time                      = 0.;

    /** One line "steps=... ": the fixed, greppable screen format. */
    std::string
    summary() const;
    /** CSV header matching csv_row(), with units. */
    static std::string
    csv_header();
    std::string
    csv_row() const;
  };
} // namespace hottear::macro
