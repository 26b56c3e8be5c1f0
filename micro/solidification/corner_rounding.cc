#include <micro/solidification/corner_rounding.h>

#include <limits>

namespace hottear::micro
{
  double
  gibbs_thomson_corner_radius(const AlloyParameters &alloy, const double temperature)
  {
    const double undercooling = liquidus_temperature(alloy) - temperature;
    if (!(undercooling > 0))
      return std::numeric_limits<double>::infinity();
    return alloy.gibbs_thomson_coefficient / undercooling;
  }
} // namespace hottear::micro
