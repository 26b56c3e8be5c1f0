#pragma once

#include <stdexcept>
#include <string>

namespace hottear::macro
{
  /**
   * Error in what the user supplied to the casting model: a parameter value,
   * a combination of entries, a mesh file. The message names the offending
   * entry ("Material/Density = -1: it must be positive") or file.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message) : std::runtime_error(message) {}
  };

  /**
   * The time integration could not continue (SUNDIALS gave up, a NaN
   * appeared). The message gives the time reached, the last step size and the
   * SUNDIALS counters, so that the user can see how the run failed.
   */
  class SolverError : public std::runtime_error
  {
  public:
    explicit SolverError(const std::string &message) : std::runtime_error(message) {}
  };
} // namespace hottear::macro
