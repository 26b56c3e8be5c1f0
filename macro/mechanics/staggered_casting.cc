#include <macro/base/exceptions.h>
#include <macro/mechanics/staggered_casting.h>

#include <sstream>

namespace hottear::macro
{
  template <int dim>
  StaggeredCasting<dim>::StaggeredCasting(ThermalModel<dim> &thermal,
                                          const MechanicsParameters &mechanics_parameters,
                                          const FeedingParameters &feeding_parameters)
      : thermal_model(thermal),
        mechanics_parameters(mechanics_parameters),
        feeding_parameters(feeding_parameters),
        csc_tracker(thermal)
  {
  }

  template <int dim>
  void
  StaggeredCasting<dim>::setup()
  {
    mechanics_model = std::make_unique<MechanicsModel<dim>>(
        mechanics_parameters, thermal_model.get_triangulation(), thermal_model.get_dof_handler());
    mechanics_model->setup(thermal_model.get_parameters().output.probe_points);
    mechanics_model->set_brittle_range_time(&thermal_model.track_solid_fraction_window(
        mechanics_parameters.brittle_range.lower, mechanics_parameters.brittle_range.upper));
    mechanics_model->initialize(
        thermal_model.time(), thermal_model.temperature(), thermal_model.solid_fraction());
    if (feeding_parameters.enabled)
    {
      feeding_model = std::make_unique<DarcyFeeding<dim>>(
          feeding_parameters, thermal_model.get_triangulation(), thermal_model.get_dof_handler());
      feeding_model->setup();
      feeding_model->set_mechanics(*mechanics_model);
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
      csc_tracker.update(end, thermal_model.solid_fraction());
      next_step = std::min(2. * next_step, thermal_model.macro_step());
    }
  }

  template class StaggeredCasting<2>;
  template class StaggeredCasting<3>;
} // namespace hottear::macro
