#pragma once

#include <deal.II/base/tensor.h>

#include <macro/mechanics/constitutive_law.h>

namespace hottear::macro
{
  /**
   * A viscous law given as a 3 x 3 in-plane viscosity matrix V (Pa s) in
   * Voigt order (xx, yy, xy) with engineering shear: [s_xx, s_yy, s_xy] = V
   * [d_xx, d_yy, 2 d_xy], d the strain rate. This is the form of the
   * effective tangent an RVE of the mush returns (docs/theory.md, eq. M7),
   * and the way it replaces the mushy-zone law at chosen quadrature points
   * (MechanicsModel::set_law_selector). Plane strain only: the out-of-plane
   * stress is s_zz = V_zz (d_xx + d_yy) with V_zz = (V(0,1) + V(1,0)) / 2,
   * which is what an isotropic Newtonian fluid gives (zeta - 2 eta / 3); it is
   * output only, and does not enter
   * the plane-strain balance. V need not be symmetric (the RVE's tangent may
   * not be); the model's linear solver then sees a non-symmetric matrix.
   */
  class ViscosityTensorLaw : public ConstitutiveLaw
  {
  public:
    explicit ViscosityTensorLaw(const dealii::Tensor<2, 3> &voigt_viscosity);

    LawResult
    update(const LawInput &input, const MaterialPointState &old) const override;

    std::string
    name() const override
    {
      return "viscosity tensor";
    }

  private:
    dealii::Tensor<2, 3> viscosity;
  };
} // namespace hottear::macro
