#pragma once

namespace hottear::micro
{
  /**
   * The binary alloy of the solidification model (spec granular-model.md
   * §2): a linearized phase diagram (straight liquidus of slope m from the
   * solvent's melting point T_m, constant partition coefficient k) down to
   * the eutectic temperature T_E, the solid diffusivity for back-diffusion,
   * and the interfacial and volumetric data used by corner rounding,
   * coalescence and shrinkage. SI units except compositions (wt%).
   * Defaults: Al-1 wt% Cu (sources in docs/solidification.md).
   */
  struct AlloyParameters
  {
    /** Partition coefficient k = c_s / c_l at the interface, in (0, 1). */
    double partition_coefficient = 0.17;
    /** Liquidus slope m, K/wt% (< 0: the liquidus falls with solute). */
    double liquidus_slope = -3.4;
    /** Nominal composition c_0, wt% (> 0, below the eutectic composition). */
    double nominal_composition = 1.0;
    /** Melting temperature T_m of the pure solvent, K. */
    double melting_temperature = 933.5;
    /** Eutectic temperature T_E, K (below the liquidus T_m + m c_0). */
    double eutectic_temperature = 821.;
    /** Solute diffusivity in the solid D_s, m^2/s (>= 0; 0 = no back-diffusion). */
    double solid_diffusivity = 3e-13;
    /** Gibbs-Thomson coefficient Gamma, K m (curvature undercooling Gamma / r). */
    double gibbs_thomson_coefficient = 2.4e-7;
    /** Solid-liquid interfacial energy gamma_sl, J/m^2. */
    double solid_liquid_energy = 0.16;
    /** Entropy of fusion per unit volume Delta S_f, J/(m^3 K). */
    double entropy_of_fusion = 1.1e6;
    /** Liquid density rho_l, kg/m^3. */
    double liquid_density = 2440.;
    /** Solidification shrinkage beta = rho_s / rho_l - 1, in [0, 1). */
    double shrinkage = 0.07;
  };

  /**
   * Throws InputError naming the first entry of @p alloy that makes no sense
   * (its value, the allowed range, and for the cross checks every entry
   * involved). Entry names are those of the scene's Solidification section.
   */
  void
  check_alloy(const AlloyParameters &alloy);

  /** Liquidus temperature T_m + m c_0 of the nominal composition, K. */
  double
  liquidus_temperature(const AlloyParameters &alloy);

  /** Eutectic composition c_E = (T_E - T_m) / m, wt%. */
  double
  eutectic_composition(const AlloyParameters &alloy);

  /**
   * Liquid composition in equilibrium with the solid at @p temperature (K),
   * (T - T_m) / m, wt%. The liquidus read backwards; meaningful between
   * the liquidus and the eutectic temperature.
   */
  double
  liquid_composition(const AlloyParameters &alloy, double temperature);

  /**
   * Scheil solid fraction at @p temperature (K): no diffusion in the solid,
   * c_l = c_0 (1 - g)^(k - 1), so g = 1 - (c_l / c_0)^(1 / (k - 1)).
   * 0 above the liquidus; at and below T_E the remaining liquid is eutectic
   * and the result is 1.
   */
  double
  scheil_solid_fraction(const AlloyParameters &alloy, double temperature);

  /**
   * Lever-rule solid fraction at @p temperature (K): complete diffusion in
   * the solid, c_l = c_0 / (1 - g (1 - k)), so g = (1 - c_0 / c_l) / (1 - k).
   * 0 above the liquidus, 1 below the solidus T_m + m c_0 / k (or T_E if
   * that is higher).
   */
  double
  lever_solid_fraction(const AlloyParameters &alloy, double temperature);
} // namespace hottear::micro
