#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/solidification/alloy.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace hottear::micro
{
  namespace
  {
    /** "Name = value unit: it must <rule>." unless @p ok (NaN and infinities never are). */
    void
    require(const bool ok,
            const std::string &name,
            const double value,
            const std::string &unit,
            const std::string &rule)
    {
      if (ok && std::isfinite(value))
        return;
      throw InputError(name + " = " + format_number(value) + (unit.empty() ? "" : " " + unit) +
                       ": it must " + rule + ".");
    }
  } // namespace

  void
  check_alloy(const AlloyParameters &a)
  {
    require(a.partition_coefficient > 0 && a.partition_coefficient < 1,
            "Partition coefficient",
            a.partition_coefficient,
            "",
            "lie in (0, 1) (a solute rejected by the solid)");
    require(a.liquidus_slope < 0,
            "Liquidus slope",
            a.liquidus_slope,
            "K/wt%",
            "be negative (the solute lowers the liquidus)");
    require(
        a.nominal_composition > 0, "Nominal composition", a.nominal_composition, "wt%", "be > 0");
    require(a.melting_temperature > 0, "Melting temperature", a.melting_temperature, "K", "be > 0");
    require(
        a.eutectic_temperature > 0, "Eutectic temperature", a.eutectic_temperature, "K", "be > 0");
    require(a.solid_diffusivity >= 0,
            "Solid diffusivity",
            a.solid_diffusivity,
            "m^2/s",
            "be >= 0 (0 = no back-diffusion)");
    require(a.gibbs_thomson_coefficient > 0,
            "Gibbs-Thomson coefficient",
            a.gibbs_thomson_coefficient,
            "K m",
            "be > 0");
    require(
        a.solid_liquid_energy > 0, "Solid-liquid energy", a.solid_liquid_energy, "J/m^2", "be > 0");
    require(
        a.entropy_of_fusion > 0, "Entropy of fusion", a.entropy_of_fusion, "J/(m^3 K)", "be > 0");
    require(a.liquid_density > 0, "Liquid density", a.liquid_density, "kg/m^3", "be > 0");
    require(a.shrinkage >= 0 && a.shrinkage < 1, "Shrinkage", a.shrinkage, "", "lie in [0, 1)");
    const double liquidus = liquidus_temperature(a);
    require(a.eutectic_temperature < liquidus,
            "Eutectic temperature",
            a.eutectic_temperature,
            "K",
            "lie below the liquidus temperature Melting temperature + Liquidus slope * Nominal "
            "composition = " +
                format_number(a.melting_temperature) + " + (" + format_number(a.liquidus_slope) +
                ") * " + format_number(a.nominal_composition) + " = " + format_number(liquidus) +
                " K (a hypoeutectic alloy); lower it or the Nominal composition");
  }

  double
  liquidus_temperature(const AlloyParameters &alloy)
  {
    return alloy.melting_temperature + alloy.liquidus_slope * alloy.nominal_composition;
  }

  double
  eutectic_composition(const AlloyParameters &alloy)
  {
    return (alloy.eutectic_temperature - alloy.melting_temperature) / alloy.liquidus_slope;
  }

  double
  liquid_composition(const AlloyParameters &alloy, const double temperature)
  {
    return (temperature - alloy.melting_temperature) / alloy.liquidus_slope;
  }

  double
  scheil_solid_fraction(const AlloyParameters &alloy, const double temperature)
  {
    if (temperature >= liquidus_temperature(alloy))
      return 0;
    if (temperature <= alloy.eutectic_temperature)
      return 1;
    const double ratio = liquid_composition(alloy, temperature) / alloy.nominal_composition;
    return 1 - std::pow(ratio, 1 / (alloy.partition_coefficient - 1));
  }

  double
  lever_solid_fraction(const AlloyParameters &alloy, const double temperature)
  {
    if (temperature >= liquidus_temperature(alloy))
      return 0;
    if (temperature <= alloy.eutectic_temperature)
      return 1;
    const double c_l = liquid_composition(alloy, temperature);
    return std::min(1., (1 - alloy.nominal_composition / c_l) / (1 - alloy.partition_coefficient));
  }
} // namespace hottear::micro
