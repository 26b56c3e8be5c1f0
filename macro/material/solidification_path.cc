#include <macro/base/exceptions.h>
#include <macro/material/solidification_path.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hottear::macro
{
  LinearPath::LinearPath(const double liquidus, const double solidus)
      : SolidificationPath(liquidus, solidus)
  {
  }

  double
  LinearPath::solid_fraction(const double temperature) const
  {
    if (temperature >= liquidus_temperature)
      return 0.;
    if (temperature <= solidus_temperature)
      return 1.;
    return (liquidus_temperature - temperature) / (liquidus_temperature - solidus_temperature);
  }

  double
  LinearPath::solid_fraction_derivative(const double temperature) const
  {
    if (temperature >= liquidus_temperature || temperature <= solidus_temperature)
      return 0.;
    return -1. / (liquidus_temperature - solidus_temperature);
  }

  void
  check_binary_alloy(const std::string &name,
                     const double liquidus,
                     const double solidus,
                     const double melting_temperature,
                     const double partition_coefficient,
                     const double eutectic_interval)
  {
    if (!(melting_temperature > liquidus))
    {
      std::ostringstream message;
      message << "Material/Melting temperature = " << melting_temperature << ": the " << name
              << " path needs the melting temperature of the pure solvent above "
                 "Material/Liquidus temperature = "
              << liquidus;
      throw InputError(message.str());
    }
    if (!(partition_coefficient > 0. && partition_coefficient < 1.))
    {
      std::ostringstream message;
      message << "Material/Partition coefficient = " << partition_coefficient
              << ": it must lie in (0, 1) for the " << name << " path";
      throw InputError(message.str());
    }
    if (!(eutectic_interval > 0. && eutectic_interval < liquidus - solidus))
    {
      std::ostringstream message;
      message << "Material/Eutectic interval = " << eutectic_interval
              << ": it must be positive and below the freezing range "
                 "Material/Liquidus temperature - Material/Solidus temperature = "
              << liquidus - solidus << " K";
      throw InputError(message.str());
    }
  }

  namespace
  {
    /**
     * The path's solidus: where its g_s reaches 1. Scheil keeps liquid down
     * to the eutectic; the lever rule is solid at
     * T_1 = (T_l - (1 - k) T_m) / k (eq. 4 with g_s = 1) when that lies above
     * the eutectic interval.
     */
    double
    end_of_solidification(const BinaryAlloyPath::Rule rule,
                          const double liquidus,
                          const double eutectic,
                          const double melting_temperature,
                          const double k,
                          const double eutectic_interval)
    {
      if (rule != BinaryAlloyPath::Rule::lever || !(k > 0. && k < 1.))
        return eutectic;
      const double solid_at = (liquidus - (1. - k) * melting_temperature) / k;
      return solid_at > eutectic + eutectic_interval && solid_at < liquidus ? solid_at : eutectic;
    }
  } // namespace

  BinaryAlloyPath::BinaryAlloyPath(const Rule rule,
                                   const double liquidus,
                                   const double solidus,
                                   const double melting_temperature,
                                   const double partition_coefficient,
                                   const double eutectic_interval)
      : SolidificationPath(liquidus,
                           end_of_solidification(rule,
                                                 liquidus,
                                                 solidus,
                                                 melting_temperature,
                                                 partition_coefficient,
                                                 eutectic_interval)),
        rule(rule), melting_temperature(melting_temperature),
        partition_coefficient(partition_coefficient), eutectic_interval(eutectic_interval),
        eutectic_temperature(solidus)
  {
    check_binary_alloy(rule == Rule::scheil ? "scheil" : "lever",
                       liquidus,
                       solidus,
                       melting_temperature,
                       partition_coefficient,
                       eutectic_interval);
    fraction_at_eutectic_start = rule_fraction(eutectic_temperature + eutectic_interval);
  }

  double
  BinaryAlloyPath::rule_fraction(const double temperature) const
  {
    if (temperature >= liquidus_temperature)
      return 0.;
    const double k = partition_coefficient;
    if (rule == Rule::scheil)
    {
      const double ratio =
          (melting_temperature - temperature) / (melting_temperature - liquidus_temperature);
      return std::clamp(1. - std::pow(ratio, 1. / (k - 1.)), 0., 1.);
    }
    // Exactly 1 at and below the path's solidus (rounding of eq. 4 there).
    if (temperature <= solidus_temperature)
      return 1.;
    const double fraction =
        (liquidus_temperature - temperature) / ((1. - k) * (melting_temperature - temperature));
    return std::clamp(fraction, 0., 1.);
  }

  double
  BinaryAlloyPath::rule_derivative(const double temperature) const
  {
    if (temperature >= liquidus_temperature || rule_fraction(temperature) >= 1.)
      return 0.;
    const double k = partition_coefficient;
    if (rule == Rule::scheil)
    {
      const double range = melting_temperature - liquidus_temperature;
      const double ratio = (melting_temperature - temperature) / range;
      return std::pow(ratio, 1. / (k - 1.) - 1.) / ((k - 1.) * range);
    }
    const double distance = melting_temperature - temperature;
    return (liquidus_temperature - melting_temperature) / ((1. - k) * distance * distance);
  }

  double
  BinaryAlloyPath::solid_fraction(const double temperature) const
  {
    const double eutectic_start = eutectic_temperature + eutectic_interval;
    if (temperature >= eutectic_start)
      return rule_fraction(temperature);
    if (temperature <= eutectic_temperature)
      return 1.;
    return fraction_at_eutectic_start +
           (1. - fraction_at_eutectic_start) * (eutectic_start - temperature) / eutectic_interval;
  }

  double
  BinaryAlloyPath::solid_fraction_derivative(const double temperature) const
  {
    const double eutectic_start = eutectic_temperature + eutectic_interval;
    if (temperature >= eutectic_start)
      return rule_derivative(temperature);
    if (temperature <= eutectic_temperature)
      return 0.;
    return -(1. - fraction_at_eutectic_start) / eutectic_interval;
  }

  std::unique_ptr<SolidificationPath>
  make_solidification_path(const std::string &name,
                           const double liquidus,
                           const double solidus,
                           const double melting_temperature,
                           const double partition_coefficient,
                           const double eutectic_interval)
  {
    if (name == "linear")
      return std::make_unique<LinearPath>(liquidus, solidus);
    if (name == "scheil" || name == "lever")
      return std::make_unique<BinaryAlloyPath>(name == "scheil" ? BinaryAlloyPath::Rule::scheil
                                                                : BinaryAlloyPath::Rule::lever,
                                               liquidus,
                                               solidus,
                                               melting_temperature,
                                               partition_coefficient,
                                               eutectic_interval);
    if (name == "micro")
      throw InputError("Material/Solidification path = micro: the path is computed by micro's "
                       "RVE solidification, which macro/ cannot call; run the scene with "
                       "`hottear cast` (it computes the table and passes it to the model), or "
                       "pass a TabulatedPath to ThermalModel");
    throw InputError("Material/Solidification path = " + name +
                     ": unknown path; use linear, scheil, lever or micro");
  }
} // namespace hottear::macro
