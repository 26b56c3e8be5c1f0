#include <macro/material/enthalpy_relation.h>

#include <algorithm>
#include <cmath>

namespace hottear::macro
{
  EnthalpyRelation::EnthalpyRelation(const double sensible_capacity,
                                     const double latent_capacity,
                                     const SolidificationPath *path)
      : sensible_capacity(sensible_capacity), latent_capacity(latent_capacity), path(path)
  {
  }

  double
  EnthalpyRelation::solid_fraction(const double temperature) const
  {
    return (path != nullptr && latent_capacity > 0.) ? path->solid_fraction(temperature) : 0.;
  }

  double
  EnthalpyRelation::enthalpy(const double temperature) const
  {
    return sensible_capacity * temperature + latent_capacity * (1. - solid_fraction(temperature));
  }

  double
  EnthalpyRelation::apparent_capacity(const double temperature) const
  {
    if (path == nullptr || latent_capacity == 0.)
      return sensible_capacity;
    return sensible_capacity - latent_capacity * path->solid_fraction_derivative(temperature);
  }

  double
  EnthalpyRelation::temperature(const double enthalpy_value) const
  {
    if (path == nullptr || latent_capacity == 0.)
      return enthalpy_value / sensible_capacity;

    // Outside the freezing range e is affine in T: no iteration.
    const double liquid_guess = (enthalpy_value - latent_capacity) / sensible_capacity;
    if (liquid_guess >= path->liquidus())
      return liquid_guess;
    const double solid_guess = enthalpy_value / sensible_capacity;
    if (solid_guess <= path->solidus())
      return solid_guess;

    // Mushy: e(T) is continuous and strictly increasing on [low, high].
    double low  = std::max(liquid_guess, path->solidus());
    double high = std::min(solid_guess, path->liquidus());
    double t    = 0.5 * (low + high);
    for (unsigned int iteration = 0; iteration < 200; ++iteration)
    {
      const double residual = enthalpy(t) - enthalpy_value;
      if (residual > 0.)
        high = t;
      else
        low = t;
      const double tolerance = 1e-12 * (std::abs(t) + 1.);
      if (high - low < tolerance)
        break;
      double next = t - residual / apparent_capacity(t);
      // Bisect whenever Newton leaves the bracket or stalls on a kink.
      if (!(next > low && next < high))
        next = 0.5 * (low + high);
      if (std::abs(next - t) < tolerance)
      {
        t = next;
        break;
      }
      t = next;
    }
    return t;
  }
} // namespace hottear::macro
