#include <macro/thermal/solver_statistics.h>

#include <sstream>

namespace hottear::macro
{
  std::string
  SolverStatistics::summary() const
  {
    std::ostringstream out;
    out << "steps=" << n_steps << " attempts=" << n_step_attempts
        << " error_test_failures=" << n_error_test_failures
        << " newton_iterations=" << n_nonlinear_iterations
        << " newton_failures=" << n_nonlinear_convergence_failures
        << " jacobian_setups=" << n_jacobian_setups << " linear_solves=" << n_linear_solves
        << " linear_iterations=" << n_linear_iterations << " last_dt=" << last_step << " s";
    return out.str();
  }

  std::string
  SolverStatistics::csv_header()
  {
    return "time_s,last_step_s,steps,step_attempts,error_test_failures,newton_iterations,"
           "newton_convergence_failures,rhs_evaluations,jacobian_setups,linear_solves,"
           "linear_iterations,recoverable_failures,wall_time_s";
  }

  std::string
  SolverStatistics::csv_row() const
  {
    std::ostringstream out;
    out.precision(10);
    out << time << ',' << last_step << ',' << n_steps << ',' << n_step_attempts << ','
        << n_error_test_failures << ',' << n_nonlinear_iterations << ','
        << n_nonlinear_convergence_failures << ',' << n_rhs_evaluations << ',' << n_jacobian_setups
        << ',' << n_linear_solves << ',' << n_linear_iterations << ',' << n_recoverable_failures
        << ',' << wall_time;
    return out.str();
  }
} // namespace hottear::macro
