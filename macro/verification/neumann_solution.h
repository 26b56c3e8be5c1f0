#pragma once

#include <cmath>
#include <stdexcept>

namespace hottear::macro::verification
{
  /**
   * The two-phase Neumann solution (docs/macro.md, eq. 20) for a semi-infinite
   * slab x > 0 of liquid at T_i, whose face x = 0 is held at T_w below the
   * melting temperature T_m from t = 0; solid and liquid share rho, c, k.
   * The front is at X(t) = 2 lambda sqrt(alpha t), where lambda solves
   *   lambda sqrt(pi) L / c = exp(-lambda^2) [ (T_m - T_w)/erf(lambda) - (T_i - T_m)/erfc(lambda)
   * ]. deal.II-free, header-only.
   */
  class NeumannSolution
  {
  public:
    NeumannSolution(const double density,
                    const double specific_heat,
                    const double conductivity,
                    const double latent_heat,
                    const double melting_temperature,
                    const double wall_temperature,
                    const double initial_temperature)
        : diffusivity(conductivity / (density * specific_heat)), melting(melting_temperature),
          wall(wall_temperature), initial(initial_temperature)
    {
      const double stefan_ratio = latent_heat / specific_heat;
      const auto residual       = [&](const double l)
      {
        return std::exp(-l * l) *
                   ((melting - wall) / std::erf(l) - (initial - melting) / std::erfc(l)) -
               l * std::sqrt(M_PI) * stefan_ratio;
      };
      // residual > 0 near 0 and < 0 for large lambda: bisection.
      double low = 1e-8, high = 10.;
      if (!(residual(low) > 0. && residual(high) < 0.))
        throw std::invalid_argument("NeumannSolution: no root (need T_w < T_m < T_i)");
      for (unsigned int i = 0; i < 200; ++i)
      {
        const double mid                  = 0.5 * (low + high);
        (residual(mid) > 0. ? low : high) = mid;
      }
      lambda = 0.5 * (low + high);
    }

    /** The constant lambda of X = 2 lambda sqrt(alpha t). */
    double
    front_constant() const
    {
      return lambda;
    }

    /** Front position X(t) (m). */
    double
    front_position(const double time) const
    {
      return 2. * lambda * std::sqrt(diffusivity * time);
    }

    /** Temperature T(x, t) (K). */
    double
    temperature(const double x, const double time) const
    {
      if (time <= 0.)
        return x > 0. ? initial : wall;
      const double eta = x / (2. * std::sqrt(diffusivity * time));
      if (eta < lambda)
        return wall + (melting - wall) * std::erf(eta) / std::erf(lambda);
      return initial - (initial - melting) * std::erfc(eta) / std::erfc(lambda);
    }

  private:
    double diffusivity;
    double melting, wall, initial;
    double lambda = 0.;
  };
} // namespace hottear::macro::verification
