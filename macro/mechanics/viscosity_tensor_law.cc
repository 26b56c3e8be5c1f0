#include <macro/mechanics/viscosity_tensor_law.h>

namespace hottear::macro
{
  using namespace dealii;

  ViscosityTensorLaw::ViscosityTensorLaw(const Tensor<2, 3> &voigt_viscosity)
      : viscosity(voigt_viscosity)
  {
  }

  LawResult
  ViscosityTensorLaw::update(const LawInput &input, const MaterialPointState &) const
  {
    const auto d = (input.strain_increment - input.thermal_strain_increment) / input.time_step;
    const double voigt_rate[3] = { d[0][0], d[1][1], 2. * d[0][1] };
    const unsigned int row_index[3][2] = { { 0, 0 }, { 1, 1 }, { 0, 1 } };
    LawResult result;
    double stress[3] = { 0., 0., 0. };
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        stress[i] += viscosity[i][j] * voigt_rate[j];
    result.stress[0][0] = stress[0];
    result.stress[1][1] = stress[1];
    result.stress[0][1] = stress[2];
    const double v_zz   = 0.5 * (viscosity[0][1] + viscosity[1][0]);
    result.stress[2][2] = v_zz * (d[0][0] + d[1][1]);

    // deal.II contracts a SymmetricTensor<4> over both eps_xy and eps_yx, so
    // C_{I,xy} = V(I, xy) reproduces the engineering shear column. Minor
    // symmetries only: a non-symmetric V is stored as it is.
    const double dt = input.time_step;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        result.tangent[row_index[i][0]][row_index[i][1]][row_index[j][0]][row_index[j][1]] =
            viscosity[i][j] / dt;
    result.tangent[2][2][0][0] = v_zz / dt;
    result.tangent[2][2][1][1] = v_zz / dt;
    return result;
  }
} // namespace hottear::macro
