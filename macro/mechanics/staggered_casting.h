#pragma once

#include <macro/criteria/csc_tracker.h>
#include <macro/feeding/darcy_feeding.h>
#include <macro/mechanics/mechanics_model.h>
#include <macro/thermal/thermal_model.h>

#include <memory>

namespace hottear::macro
{
  /**
   * The thermal model, the mechanics, the feeding flow and the CSC tracker
   * advanced together, staggered on the thermal model's macro steps
   * (docs/macro.md, "Mechanics"): each step runs the thermal model to its
   * end (advance_to), then the mechanics with that step's T and g_s, then
   * the Darcy feeding with g_s, dg_s/dt over the step and the solid
   * velocity. A mechanics step that fails rejects the thermal step too
   * (restore_state): both are redone with half the step, down to
   * Mechanics/Solver/Minimum step; the step grows back by doubling after
   * success.
   *
   * Holds a reference to the thermal model (set up, at its initial state),
   * which must outlive this object; owns the rest.
   */
  template <int dim> class StaggeredCasting
  {
  public:
    StaggeredCasting(ThermalModel<dim> &thermal,
                     const MechanicsParameters &mechanics_parameters,
                     const FeedingParameters &feeding_parameters);

    /** Mechanics and feeding set-up (InputError) and their state at the thermal model's time(). */
    void
    setup();

    /**
     * Advances every model to @p t (> time()). Throws SolverError with the
     * mechanics' report (time, step, residuals) when a step fails at
     * Minimum step.
     */
    void
    advance_to(const double t);

    const ThermalModel<dim> &
    thermal() const
    {
      return thermal_model;
    }
    const MechanicsModel<dim> &
    mechanics() const
    {
      return *mechanics_model;
    }
    /** Null unless Feeding/Enabled. */
    const DarcyFeeding<dim> *
    feeding() const
    {
      return feeding_model.get();
    }
    const CscTracker<dim> &
    csc() const
    {
      return csc_tracker;
    }
    /** Steps taken and steps rejected (cut) so far. */
    unsigned int
    n_steps() const
    {
      return steps;
    }
    unsigned int
    n_cuts() const
    {
      return cuts;
    }

  private:
    ThermalModel<dim> &thermal_model;
    MechanicsParameters mechanics_parameters;
    FeedingParameters feeding_parameters;
    std::unique_ptr<MechanicsModel<dim>> mechanics_model;
    std::unique_ptr<DarcyFeeding<dim>> feeding_model;
    CscTracker<dim> csc_tracker;
    /** The step to try next (s): the macro step, halved by cuts, doubled back. */
    double next_step = 0.;
    unsigned int steps = 0, cuts = 0;
  };
} // namespace hottear::macro
