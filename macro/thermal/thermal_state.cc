#include <macro/base/exceptions.h>
#include <macro/thermal/thermal_state.h>

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

namespace hottear::macro
{
  namespace
  {
    constexpr std::uint64_t format_tag = 0x68747468726d3032ULL; // "htthrm02"

    template <typename T>
    void
    put(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }

    template <typename T>
    T
    get(std::istream &in)
    {
      T value{};
      in.read(reinterpret_cast<char *>(&value), sizeof(T));
      if (!in)
        throw SolverError("thermal state: the file ends early (truncated or not a state)");
      return value;
    }

    void
    put_vector(std::ostream &out, const dealii::TrilinosWrappers::MPI::Vector &v)
    {
      const std::uint64_t n = v.locally_owned_size();
      put(out, n);
      out.write(reinterpret_cast<const char *>(v.begin()), n * sizeof(double));
    }

    void
    get_vector(std::istream &in, dealii::TrilinosWrappers::MPI::Vector &v, const char *name)
    {
      const auto n = get<std::uint64_t>(in);
      if (n != v.locally_owned_size())
        throw SolverError(std::string("thermal state: ") + name + " has " + std::to_string(n) +
                          " entries on this rank, the model " +
                          std::to_string(v.locally_owned_size()) +
                          " (another mesh, partition or number of ranks)");
      in.read(reinterpret_cast<char *>(v.begin()), n * sizeof(double));
      if (!in)
        throw SolverError("thermal state: the file ends early (truncated or not a state)");
    }
  } // namespace

  void
  ThermalState::write(std::ostream &out) const
  {
    put(out, format_tag);
    put(out, time);
    put(out, next_step);
    put(out, heat_received);
    put_vector(out, enthalpy);
    put_vector(out, liquidus_time);
    put_vector(out, solidus_time);
    put(out, static_cast<std::uint64_t>(fraction_time.size()));
    put(out, static_cast<std::uint64_t>(window_time.size()));
    for (const auto &v : fraction_time)
      put_vector(out, v);
    for (const auto &v : window_time)
      put_vector(out, v);
    const auto &s = statistics;
    put(out, s.time);
    put(out, s.last_step);
    for (const long value : { s.n_steps,
                              s.n_step_attempts,
                              s.n_error_test_failures,
                              s.n_nonlinear_iterations,
                              s.n_nonlinear_convergence_failures,
                              s.n_rhs_evaluations,
                              s.n_jacobian_setups,
                              s.n_linear_solves,
                              s.n_linear_iterations,
                              s.n_recoverable_failures })
      put(out, static_cast<std::int64_t>(value));
    put(out, s.wall_time);
  }

  void
  ThermalState::read(std::istream &in)
  {
    if (get<std::uint64_t>(in) != format_tag)
      throw SolverError("thermal state: not a thermal state (wrong format tag)");
    time          = get<double>(in);
    next_step     = get<double>(in);
    heat_received = get<double>(in);
    get_vector(in, enthalpy, "the enthalpy");
    get_vector(in, liquidus_time, "the liquidus times");
    get_vector(in, solidus_time, "the solidus times");
    const auto n_fractions = get<std::uint64_t>(in);
    const auto n_windows   = get<std::uint64_t>(in);
    if (n_fractions != fraction_time.size() || n_windows != window_time.size())
      throw SolverError("thermal state: it tracks " + std::to_string(n_fractions) +
                        " solid fractions and " + std::to_string(n_windows) +
                        " solid-fraction windows, the model " +
                        std::to_string(fraction_time.size()) + " and " +
                        std::to_string(window_time.size()) +
                        " (written with other criteria enabled)");
    for (auto &v : fraction_time)
      get_vector(in, v, "a solid-fraction crossing time");
    for (auto &v : window_time)
      get_vector(in, v, "a solid-fraction window time");
    auto &s     = statistics;
    s.time      = get<double>(in);
    s.last_step = get<double>(in);
    for (long *value : { &s.n_steps,
                         &s.n_step_attempts,
                         &s.n_error_test_failures,
                         &s.n_nonlinear_iterations,
                         &s.n_nonlinear_convergence_failures,
                         &s.n_rhs_evaluations,
                         &s.n_jacobian_setups,
                         &s.n_linear_solves,
                         &s.n_linear_iterations,
                         &s.n_recoverable_failures })
      *value = static_cast<long>(get<std::int64_t>(in));
    s.wall_time = get<double>(in);
  }
} // namespace hottear::macro
