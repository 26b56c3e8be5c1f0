#pragma once

#include <macro/mechanics/constitutive_law.h>

namespace hottear::macro
{
  /**
   * Newtonian viscous law sigma = zeta tr(d) 1 + 2 eta dev(d), d = (strain
   * increment - thermal strain increment) / dt: the liquid and the mush below
   * the coherency fraction (eta, zeta: Mechanics/Mush/Liquid shear and bulk
   * viscosity, small numerical values, docs/theory.md eq. M6), and the
   * reference the ViscosityTensorLaw is checked against. Pa s.
   */
  class LinearViscousLaw : public ConstitutiveLaw
  {
  public:
    LinearViscousLaw(const double shear_viscosity, const double bulk_viscosity);

    LawResult
    update(const LawInput &input, const MaterialPointState &old) const override;

    std::string
    name() const override
    {
      return "linear viscous";
    }

  private:
    double shear_viscosity;
    double bulk_viscosity;
  };
} // namespace hottear::macro
