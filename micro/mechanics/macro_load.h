#pragma once

#include <micro/mechanics/network_system.h>

#include <array>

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
} // namespace hottear::micro
