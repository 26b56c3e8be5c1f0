#pragma once

#include <micro/mechanics/load_case.h>
#include <micro/mechanics/network_system.h>

#include <array>
#include <limits>

namespace hottear::micro
{
  /**
   * D from its Voigt components (D_xx, D_yy, D_xy), 1/s; D_xy is the tensor
   * component (half the engineering shear rate).
   */
  Eigen::Matrix2d
  strain_rate_tensor(const std::array<double, 3> &components);

  /** The deviatoric part D - tr(D)/2 I. */
  Eigen::Matrix2d
  deviatoric(const Eigen::Matrix2d &D);

  /**
   * The conditions of a periodic RVE under the macroscopic strain rate
   * @p D (its symmetric part; undrained: its deviatoric part) and liquid
   * pressure @p P (Pa; drained the mean liquid pressure, undrained the
   * mean total pressure -tr(sigma)/2). The pressures are solved relative
   * to P (the gauge of the tension test).
   */
  BoundaryConditions
  macro_conditions(const Eigen::Matrix2d &D,
                   double P,
                   MacroFeeding feeding = MacroFeeding::drained,
                   SupplyRule supply    = SupplyRule::liquid_area);

  /**
   * Permeability tensor (m^2, per unit depth) of a periodic RVE at the
   * geometry of @p state with its grains at rest: a mean pressure gradient
   * along X, then Y, and the volume-averaged flux (the computation of
   * compute_permeability, at the current film widths; the channel vectors
   * mapped by F = I + G). @p fixed_grains is a system kept for this (its
   * layout is that of fixed grains); @p viscosity in Pa s.
   */
  Eigen::Matrix2d
  periodic_permeability(NetworkSystem &fixed_grains, const NetworkState &state, double viscosity);

  /**
   * The macroscopic load as a load case of the stepping engine
   * (StepEngine): a periodic RVE under D and P (macro_conditions), which may
   * change between advances (set_input). Its strain measure is |D|_F t,
   * accumulated over the inputs; its records hold the volume-averaged
   * stresses (MacroAverages), the supply as the feeding rate and the
   * network's pressures and balances.
   *
   * The topology must outlive the object (the parameters are copied).
   */
  class MacroLoadCase : public LoadCase
  {
  public:
    MacroLoadCase(const Topology &topology,
                  const MechanicsParameters &mechanics,
                  MacroFeeding feeding = MacroFeeding::drained,
                  SupplyRule supply    = SupplyRule::liquid_area,
                  double final_strain  = std::numeric_limits<double>::infinity());

    /** D (1/s) and P (Pa) from time @p t_begin (s) on; the strain so far is kept. */
    void
    set_input(const Eigen::Matrix2d &D, double P, double t_begin);

    /** A checkpointed input: D, P, its start time and the strain there. */
    void
    resume(const Eigen::Matrix2d &D, double P, double t_begin, double strain_begin);
    /** The input's D as given (before the undrained projection), P, start time and strain there. */
    const Eigen::Matrix2d &
    input_strain_rate() const
    {
      return input_D;
    }
    double
    input_pressure() const
    {
      return conditions_.macro.pressure;
    }
    double
    input_time() const
    {
      return t_begin;
    }
    double
    input_strain() const
    {
      return strain_begin;
    }

    const BoundaryConditions &
    conditions(double t) const override;
    /** |D|_F L_V, m/s: the tear test's scale. */
    double
    velocity_scale() const override;
    /** |D|_F of the imposed (undrained: deviatoric) D, 1/s. */
    double
    strain_rate() const override;
    /** The strain at @p t_begin plus |D|_F (t - t_begin). */
    double
    strain(double t) const override;
    /** Where |D|_F t reaches the final strain (+infinity by default), s. */
    double
    end_time() const override;
    StepRecord
    record(const NetworkSystem &system,
           const NetworkState &state,
           const NetworkSolution &solution,
           double t,
           unsigned n_steps) const override;

  private:
    const Topology &topology;
    const MechanicsParameters mechanics;
    MacroFeeding feeding;
    SupplyRule supply;
    double final_strain;
    BoundaryConditions conditions_;
    double t_begin = 0, strain_begin = 0;
    Eigen::Matrix2d input_D = Eigen::Matrix2d::Zero();
  };
} // namespace hottear::micro
