#include <macro/mechanics/elasto_viscoplastic_law.h>

#include <algorithm>
#include <cmath>

namespace hottear::macro
{
  using namespace dealii;

  namespace
  {
    constexpr double gas_constant = 8.314462618; // J/mol/K
  }

  double
  NortonHoffData::young_modulus(const double temperature) const
  {
    if (temperature <= temperature_cold)
      return young_modulus_cold;
    if (temperature >= temperature_hot)
      return young_modulus_hot;
    const double s = (temperature - temperature_cold) / (temperature_hot - temperature_cold);
    return young_modulus_cold + s * (young_modulus_hot - young_modulus_cold);
  }

  double
  NortonHoffData::norton_coefficient(const double temperature) const
  {
    if (norton_prefactor == 0.)
      return 0.;
    return norton_prefactor * std::exp(-activation_energy / (gas_constant * temperature));
  }

  ElastoViscoplasticLaw::ElastoViscoplasticLaw(const NortonHoffData &data) : parameters(data) {}

  LawResult
  ElastoViscoplasticLaw::update(const LawInput &input, const MaterialPointState &old) const
  {
    const double E     = parameters.young_modulus(input.temperature);
    const double nu    = parameters.poisson_ratio;
    const double G     = E / (2. * (1. + nu));
    const double K     = E / (3. * (1. - 2. * nu));
    const double A     = parameters.norton_coefficient(input.temperature);
    const double n     = parameters.norton_exponent;
    const double dt    = input.time_step;
    const auto I_dev   = deviator_tensor<3>();
    const auto one     = unit_symmetric_tensor<3>();
    const auto d_mech  = input.strain_increment - input.thermal_strain_increment;
    const auto s_trial = deviator(old.stress) + 2. * G * deviator(d_mech);
    const double p_new = trace(old.stress) / 3. + K * trace(d_mech);
    const double s_norm      = s_trial.norm();
    const double sigma_trial = std::sqrt(1.5) * s_norm;

    LawResult result;
    result.tangent = 3. * K * (1. / 3.) * outer_product(one, one) + 2. * G * I_dev;
    if (A == 0. || sigma_trial <= 0.)
    {
      result.stress = s_trial + p_new * one;
      return result;
    }

    // f(dp) = dp - dt A (sigma_trial - 3 G dp)^n, increasing in dp on
    // [0, sigma_trial / 3G]; f(0) < 0 < f(sigma_trial / 3G).
    const double upper = sigma_trial / (3. * G);
    double low = 0., high = upper;
    double dp          = std::min(upper * 0.5, dt * A * std::pow(sigma_trial, n));
    bool converged     = false;
    double derivative  = 0.;
    for (unsigned int it = 0; it < 200; ++it)
    {
      const double sigma = std::max(sigma_trial - 3. * G * dp, 0.);
      const double rate  = dt * A * std::pow(sigma, n);
      const double f     = dp - rate;
      derivative         = dt * A * n * std::pow(sigma, n - 1.); // d rate / d sigma
      if (f > 0.)
        high = dp;
      else
        low = dp;
      if (std::abs(f) <= 1e-14 * upper + 1e-300)
      {
        converged = true;
        break;
      }
      double next = dp - f / (1. + 3. * G * derivative);
      if (!(next > low && next < high))
        next = 0.5 * (low + high);
      if (high - low <= 1e-15 * upper)
      {
        dp        = next;
        converged = true;
        break;
      }
      dp = next;
    }
    const double sigma_eq = sigma_trial - 3. * G * dp;
    const double theta    = sigma_eq / sigma_trial;
    const auto normal     = s_trial / s_norm;
    result.stress         = theta * s_trial + p_new * one;
    result.viscoplastic_strain_increment = 1.5 * dp / sigma_trial * s_trial;
    const double gamma = 3. * G * derivative / (1. + 3. * G * derivative) - (1. - theta);
    result.tangent     = K * outer_product(one, one) +
                     2. * G * (theta * I_dev - gamma * outer_product(normal, normal));
    result.converged = converged && std::isfinite(sigma_eq);
    return result;
  }
} // namespace hottear::macro
