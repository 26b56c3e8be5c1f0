#pragma once

#include <micro/mechanics/network_system.h>
#include <micro/mechanics/step_record.h>

#include <array>
#include <vector>

namespace hottear::micro
{
  /**
   * What a load case supplies to the stepping engine (StepEngine): the
   * boundary conditions of a solve, the scales of the load, the end of the
   * run and what a history record holds. Everything else (step control,
   * closure events, coalescence, locking, cavitation, sliding, balances,
   * solidification during the load, records and observers) is the
   * engine's. The tension test is TensionLoad (tension_load.h); a
   * macroscopic strain rate D and pressure P is another implementation.
   *
   * A load case may change between StepEngine::advance_to calls (a new D
   * for the next macro step); within one call the engine assumes its
   * answers depend only on the time passed.
   */
  class LoadCase
  {
  public:
    virtual ~LoadCase() = default;

    /**
     * The boundary conditions of a solve at time @p t (s): imposed side
     * velocities, pressures, grain pressures (for the macro case: D, P).
     * The reference stays valid until the next call.
     */
    virtual const BoundaryConditions &
    conditions(double t) const = 0;

    /**
     * The velocity scale of the load, m/s (tension: the pull velocity
     * eps_dot L_V): the tear test compares grain motions with it.
     */
    virtual double
    velocity_scale() const = 0;

    /**
     * The rate of the load's strain measure, 1/s (tension: eps_dot; macro:
     * |D|_F): StepParameters::max_strain_increment / strain_rate() bounds
     * the step. 0: no strain bound.
     */
    virtual double
    strain_rate() const = 0;

    /** The load's strain at time @p t (records, events, messages). */
    virtual double
    strain(double t) const = 0;

    /**
     * Where StepEngine::run() ends, s (tension: final strain / eps_dot);
     * +infinity for a load that is advanced step by step only.
     */
    virtual double
    end_time() const = 0;

    /**
     * Pairs of sides that pores must not link: a connected path of pore
     * channels from one to the other cuts the load path, and the RVE is
     * torn (tension: bottom and top, across the pull). Empty: no tear test.
     */
    virtual std::vector<std::array<Side, 2>>
    tear_sides() const
    {
      return {};
    }

    /**
     * The load's columns of a history record at time @p t (time, strain,
     * stresses, side lengths) and the network's (pressures, dissipation,
     * liquid area, balances, clusters); the engine adds its own (StepRecord).
     */
    virtual StepRecord
    record(const NetworkSystem &system,
           const NetworkState &state,
           const NetworkSolution &solution,
           double t,
           unsigned n_steps) const = 0;
  };
} // namespace hottear::micro
