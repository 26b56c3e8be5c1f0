#pragma once

#include <macro/mechanics/constitutive_law.h>

namespace hottear::macro
{
  /**
   * Temperature-dependent data of the solid / coherent-mush law
   * (docs/theory.md, eq. M3-M5): Young's modulus linear in T between
   * (temperature_cold, young_modulus_cold) and (temperature_hot,
   * young_modulus_hot), constant outside; a constant Poisson ratio; the
   * Norton-Hoff creep rate eps_vp = A(T) sigma_eq^n with A(T) = A_0
   * exp(-Q / (R T)). A_0 = 0 makes the law linear elastic.
   */
  struct NortonHoffData
  {
    /** Pa */
    double young_modulus_cold = 70e9;
    double young_modulus_hot  = 20e9;
    /** K */
    double temperature_cold = 300.;
    double temperature_hot  = 850.;
    double poisson_ratio    = 0.33;
    /** A_0, Pa^-n / s */
    double norton_prefactor = 3e-25;
    /** Q, J/mol */
    double activation_energy = 142e3;
    /** n */
    double norton_exponent = 4.4;

    /** E(T), Pa. */
    double
    young_modulus(const double temperature) const;
    /** A(T), Pa^-n / s. */
    double
    norton_coefficient(const double temperature) const;
  };

  /**
   * Thermo-elasto-viscoplastic law of the solid and of the coherent mush:
   * hypoelastic isotropic elasticity with E(T), in series with a Norton-Hoff
   * (Perzyna without a yield stress) viscoplastic flow along the stress
   * deviator, integrated by backward Euler (radial return on the
   * equivalent-stress equation sigma_eq = sigma_tr - 3 G dp, dp = dt A
   * sigma_eq^n, solved by a safeguarded Newton iteration). The tangent is the
   * consistent one: K 1x1 + 2G [theta I_dev - gamma n x n].
   */
  class ElastoViscoplasticLaw : public ConstitutiveLaw
  {
  public:
    explicit ElastoViscoplasticLaw(const NortonHoffData &data);

    LawResult
    update(const LawInput &input, const MaterialPointState &old) const override;

    std::string
    name() const override
    {
      return "norton-hoff";
    }

    const NortonHoffData &
    data() const
    {
      return parameters;
    }

  private:
    NortonHoffData parameters;
  };
} // namespace hottear::macro
