#include <macro/mechanics/linear_viscous_law.h>

namespace hottear::macro
{
  using namespace dealii;

  LinearViscousLaw::LinearViscousLaw(const double shear_viscosity, const double bulk_viscosity)
      : shear_viscosity(shear_viscosity), bulk_viscosity(bulk_viscosity)
  {
  }

  LawResult
  LinearViscousLaw::update(const LawInput &input, const MaterialPointState &) const
  {
    const auto one = unit_symmetric_tensor<3>();
    LawResult result;
    result.tangent = (bulk_viscosity * outer_product(one, one) +
                      2. * shear_viscosity * deviator_tensor<3>()) /
                     input.time_step;
    result.stress = result.tangent * (input.strain_increment - input.thermal_strain_increment);
    return result;
  }
} // namespace hottear::macro
