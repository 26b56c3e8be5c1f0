#pragma once
// Bitwise comparison of thermal states (tests of the step-by-step model).

#include <deal.II/base/mpi.h>

#include <macro/thermal/thermal_model.h>

#include <cstring>
#include <string>

namespace hottear::macro::test_scenes
{
  /** Entries (summed over ranks) whose bits differ between two owned vectors. */
  inline unsigned long
  n_bitwise_differences(const dealii::TrilinosWrappers::MPI::Vector &a,
                        const dealii::TrilinosWrappers::MPI::Vector &b)
  {
    unsigned long n = 0;
    const auto size = a.locally_owned_size();
    if (size != b.locally_owned_size())
      n = size + 1;
    else
      for (unsigned int i = 0; i < size; ++i)
        n += std::memcmp(a.begin() + i, b.begin() + i, sizeof(double)) != 0;
    return dealii::Utilities::MPI::sum(n, a.get_mpi_communicator());
  }

  /**
   * Differing entries between two states: enthalpy, crossing times, time,
   * next step, heat received and the step counters (wall time excluded).
   */
  inline unsigned long
  n_bitwise_differences(const ThermalState &a, const ThermalState &b)
  {
    const auto same = [](const double x, const double y)
    { return std::memcmp(&x, &y, sizeof(double)) == 0; };
    unsigned long n = n_bitwise_differences(a.enthalpy, b.enthalpy) +
                      n_bitwise_differences(a.liquidus_time, b.liquidus_time) +
                      n_bitwise_differences(a.solidus_time, b.solidus_time);
    n += !same(a.time, b.time) + !same(a.next_step, b.next_step) +
         !same(a.heat_received, b.heat_received);
    n += (a.statistics.n_steps != b.statistics.n_steps) +
         (a.statistics.n_nonlinear_iterations != b.statistics.n_nonlinear_iterations) +
         (a.statistics.n_jacobian_setups != b.statistics.n_jacobian_setups);
    return n;
  }
} // namespace hottear::macro::test_scenes
