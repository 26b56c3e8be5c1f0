#pragma once

#include <macro/criteria/csc_tracker.h>
#include <macro/feeding/darcy_feeding.h>
#include <macro/mechanics/mechanics_model.h>
#include <macro/thermal/thermal_model.h>

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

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
   * success. A StepCheck (the coupling) may reject a successful step the
   * same way, or ask for it to be solved again (redo).
   *
   * Holds a reference to the thermal model (set up, at its initial state),
   * which must outlive this object; owns the rest.
   */
  template <int dim> class StaggeredCasting
  {
  public:
    /** What a StepCheck decides about a step whose thermal, mechanics and feeding solves succeeded. */
    struct StepVerdict
    {
      enum Action
      {
        /** Keep the step. */
        accept,
        /** Reject it and solve the same step again (e.g. with new laws: a two-way iteration). */
        redo,
        /** Reject it and retry with half the step (a recoverable failure). */
        cut
      } action = accept;
      /** Why, for the message when a cut cannot be halved any more. */
      std::string reason;
    };
    /**
     * Called on every rank after each successful step from @p start to @p end
     * (s) and before it is committed (CSC, counters): how the RVEs of the
     * coupling take part in the step. Must return the same verdict on every
     * rank.
     */
    using StepCheck = std::function<StepVerdict(const double start, const double end)>;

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

    /** Installs @p check (empty: none). Set before the first advance_to(). */
    void
    set_step_check(const StepCheck &check)
    {
      step_check = check;
    }

    /**
     * Writes this rank's part of the state at a step boundary (mechanics
     * state, CSC history, the step control and counters), binary; load()
     * into a casting set up on the same mesh and ranks continues bit for
     * bit (the feeding holds no history: it is solved again every step).
     */
    void
    save(std::ostream &out) const;
    /** Reads what save() wrote; throws SolverError if it does not fit. */
    void
    load(std::istream &in);

    /** The mechanics, for a LawSelector (two-way coupling). */
    MechanicsModel<dim> &
    mutable_mechanics()
    {
      return *mechanics_model;
    }
    /** Null unless Feeding/Enabled, for a Permeability (two-way coupling). */
    DarcyFeeding<dim> *
    mutable_feeding()
    {
      return feeding_model.get();
    }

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
    StepCheck step_check;
  };
} // namespace hottear::macro
