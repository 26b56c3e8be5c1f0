#pragma once

#include <micro/mechanics/boundary_conditions.h>

namespace hottear::micro
{
  /** Global velocity component (0 = X, 1 = Y) normal to side @p s. */
  inline unsigned
  normal_component(const Side s)
  {
    return (s == Side::left || s == Side::right) ? 0 : 1;
  }

  /** The imposed velocity of side @p s along its outward normal, m/s. */
  inline double
  side_normal_velocity(const BoundaryConditions &conditions, const Side s)
  {
    return conditions[s].velocity * outward_normal(s)[normal_component(s)];
  }
} // namespace hottear::micro
