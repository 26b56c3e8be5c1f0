#pragma once

#include <micro/mechanics/load_case.h>
#include <micro/mechanics/load_cases.h>

namespace hottear::micro
{
  /**
   * The tension test of spec section 4 as a load case of the stepping
   * engine: the left and bottom sides are symmetry planes, the right side
   * moves at eps_dot L_V, the top carries P_0 (on its grains, and on the
   * liquid when fed). Its records: the total stress through the pulled and
   * the bottom side per their current lengths, and the Terzaghi effective
   * stress (docs/theory.md section 7, "Stresses").
   *
   * The topology must outlive the object (the parameters are copied).
   */
  class TensionLoad : public LoadCase
  {
  public:
    TensionLoad(const Topology &topology,
                const MechanicsParameters &mechanics,
                const TensionParameters &tension);

    /** The same at every time (tension_conditions). */
    const BoundaryConditions &
    conditions(double t) const override;

    /** The pull velocity eps_dot L_V, m/s. */
    double
    velocity_scale() const override;

    /** eps_dot, 1/s. */
    double
    strain_rate() const override;

    /** eps_dot t. */
    double
    strain(double t) const override;

    /** final strain / eps_dot, s. */
    double
    end_time() const override;

    /** Bottom and top: a crack of pores across the pull. */
    std::vector<std::array<Side, 2>>
    tear_sides() const override;

    StepRecord
    record(const NetworkSystem &system,
           const NetworkState &state,
           const NetworkSolution &solution,
           double t,
           unsigned n_steps) const override;

  private:
    const Topology &topology;
    const MechanicsParameters mechanics;
    const TensionParameters tension;
    BoundaryConditions conditions_;
  };
} // namespace hottear::micro
