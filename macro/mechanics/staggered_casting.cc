#include <macro/base/exceptions.h>
#include <macro/mechanics/staggered_casting.h>

#include <cstdint>
#include <istream>
#include <ostream>
#include <sstream>
#include <type_traits>

namespace hottear::macro
{
  template <int dim>
  StaggeredCasting<dim>::StaggeredCasting(ThermalModel<dim> &thermal,
                                          const MechanicsParameters &mechanics_parameters,
                                          const FeedingParameters &feeding_parameters)
      : thermal_model(thermal),
        mechanics_parameters(mechanics_parameters),
        feeding_parameters(feeding_parameters),
        csc_tracker(thermal.get_dof_handler())
  {
  }

  template <int dim>
  void
  StaggeredCasting<dim>::setup()
  {
    mechanics_model = std::make_unique<MechanicsModel<dim>>(
        mechanics_parameters, thermal_model.get_triangulation(), thermal_model.get_dof_handler());
    mechanics_model->setup(thermal_model.get_parameters().output.probe_points);
    mechanics_model->initialize(
        thermal_model.time(), thermal_model.temperature(), thermal_model.solid_fraction());
    if (feeding_parameters.enabled)
    {
      feeding_model = std::make_unique<DarcyFeeding<dim>>(
          feeding_parameters, thermal_model.get_triangulation(), thermal_model.get_dof_handler());
      feeding_model->setup();
      // The pressure at the start: no shrinkage or deformation yet, so the
      // metallostatic pressure where the liquid is connected to the feeder.
      dealii::TrilinosWrappers::MPI::Vector no_rate(thermal_model.solid_fraction());
      no_rate = 0.;
      feeding_model->solve(thermal_model.solid_fraction(), no_rate, nullptr, nullptr);
    }
    csc_tracker.initialize(thermal_model.time(), thermal_model.solid_fraction());
    next_step = thermal_model.macro_step();
  }

  template <int dim>
  void
  StaggeredCasting<dim>::advance_to(const double t)
  {
    using Vector = dealii::TrilinosWrappers::MPI::Vector;
    const double minimum = mechanics_parameters.solver.minimum_step;
    while (thermal_model.time() < t * (1. - 1e-14))
    {
      const double start = thermal_model.time();
      const double step  = std::min(next_step, t - start);
      const double end   = (t - start - step <= 1e-12 * t) ? t : start + step;
      const ThermalState saved = thermal_model.save_state();
      // Only a StepCheck can reject a step the mechanics accepted.
      MechanicsState saved_mechanics;
      if (step_check)
        saved_mechanics = mechanics_model->save_state();
      const Vector solid_before = thermal_model.solid_fraction();
      thermal_model.advance_to(end);
      if (!mechanics_model->step(end, thermal_model.temperature(), thermal_model.solid_fraction()))
      {
        thermal_model.restore_state(saved);
        ++cuts;
        next_step = 0.5 * step;
        if (next_step < minimum)
        {
          std::ostringstream message;
          message << mechanics_model->failure_report() << "; the step was cut to " << step
                  << " s and cannot be halved below Mechanics/Solver/Minimum step = " << minimum
                  << " s (the thermal step was rejected too: the run stops at t = " << start
                  << " s)";
          throw SolverError(message.str());
        }
        continue;
      }
      ++steps;
      if (feeding_model)
      {
        const auto &dofs = thermal_model.get_dof_handler();
        const MPI_Comm comm = thermal_model.get_triangulation().get_communicator();
        Vector now(dofs.locally_owned_dofs(), comm), before(dofs.locally_owned_dofs(), comm);
        now    = thermal_model.solid_fraction();
        before = solid_before;
        now -= before;
        now /= (end - start);
        Vector rate(thermal_model.solid_fraction());
        rate = now;
        feeding_model->solve(thermal_model.solid_fraction(),
                             rate,
                             &mechanics_model->get_dof_handler(),
                             &mechanics_model->velocity());
      }
      if (step_check)
      {
        const StepVerdict verdict = step_check(start, end);
        if (verdict.action != StepVerdict::accept)
        {
          thermal_model.restore_state(saved);
          mechanics_model->restore_state(saved_mechanics);
          if (verdict.action == StepVerdict::redo)
            continue;
          ++cuts;
          next_step = 0.5 * step;
          if (next_step < minimum)
            throw SolverError(verdict.reason + "; the step was cut to " + std::to_string(step) +
                              " s and cannot be halved below Mechanics/Solver/Minimum step = " +
                              std::to_string(minimum) + " s (the run stops at t = " +
                              std::to_string(start) + " s)");
          continue;
        }
      }
      csc_tracker.update(end, thermal_model.solid_fraction());
      next_step = std::min(2. * next_step, thermal_model.macro_step());
    }
  }

  namespace
  {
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
      return value;
    }
    void
    put_vector(std::ostream &out, const dealii::TrilinosWrappers::MPI::Vector &v)
    {
      put(out, static_cast<std::uint64_t>(v.locally_owned_size()));
      out.write(reinterpret_cast<const char *>(v.begin()), v.locally_owned_size() * sizeof(double));
    }
    void
    get_vector(std::istream &in, dealii::TrilinosWrappers::MPI::Vector &v)
    {
      const auto n = get<std::uint64_t>(in);
      if (!in || n != v.locally_owned_size())
        throw SolverError("mechanics state: a vector of " + std::to_string(n) +
                          " entries for a partition of " + std::to_string(v.locally_owned_size()));
      in.read(reinterpret_cast<char *>(v.begin()), n * sizeof(double));
    }
  } // namespace

  template <int dim>
  void
  StaggeredCasting<dim>::save(std::ostream &out) const
  {
    static_assert(std::is_trivially_copyable_v<MaterialPointState>);
    const MechanicsState state = mechanics_model->save_state();
    put(out, state.time);
    put(out, state.last_step);
    put(out, static_cast<std::uint64_t>(state.states.size()));
    out.write(reinterpret_cast<const char *>(state.states.data()),
              state.states.size() * sizeof(MaterialPointState));
    put_vector(out, state.displacement);
    put_vector(out, state.velocity);
    csc_tracker.save(out);
    put(out, next_step);
    put(out, steps);
    put(out, cuts);
  }

  template <int dim>
  void
  StaggeredCasting<dim>::load(std::istream &in)
  {
    MechanicsState state = mechanics_model->save_state();
    state.time      = get<double>(in);
    state.last_step = get<double>(in);
    const auto n    = get<std::uint64_t>(in);
    if (!in || n != state.states.size())
      throw SolverError("mechanics state: " + std::to_string(n) +
                        " quadrature points for a model of " +
                        std::to_string(state.states.size()));
    in.read(reinterpret_cast<char *>(state.states.data()), n * sizeof(MaterialPointState));
    get_vector(in, state.displacement);
    get_vector(in, state.velocity);
    csc_tracker.load(in);
    next_step = get<double>(in);
    steps     = get<unsigned int>(in);
    cuts      = get<unsigned int>(in);
    if (!in)
      throw SolverError("mechanics state: the file is truncated");
    mechanics_model->restore_state(state);
  }

  template class StaggeredCasting<2>;
  template class StaggeredCasting<3>;
} // namespace hottear::macro
