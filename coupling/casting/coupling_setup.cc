#include <macro/base/exceptions.h>

#include <coupling/casting/coupling_setup.h>
#include <coupling/casting/rve_factory.h>

namespace hottear::coupling
{
  void
  check_coupled_scene(const CouplingParameters &coupling,
                      const macro::MechanicsParameters &mechanics,
                      const unsigned int dimension)
  {
    if (!coupling.enabled())
      return;
    if (!mechanics.enabled)
      throw macro::InputError("Coupling/Mode = " + coupling.mode +
                              " needs Mechanics/Enabled = true (the RVEs take the strain rate "
                              "of the mechanics)");
    if (dimension != 2)
      throw macro::InputError("Coupling/Mode = " + coupling.mode +
                              " needs Geometry/Dimension = 2 (the RVEs are 2-D)");
    check_rve_available(coupling);
  }

  DummyRve::Settings
  dummy_settings(const CouplingParameters &coupling,
                 const macro::MechanicsParameters &mechanics,
                 const macro::FeedingParameters &feeding,
                 const macro::SolidificationPath &path)
  {
    DummyRve::Settings dummy;
    dummy.shear_viscosity        = mechanics.mush.liquid_shear_viscosity;
    dummy.bulk_viscosity         = mechanics.mush.liquid_bulk_viscosity;
    dummy.viscosity_factor       = coupling.dummy.viscosity_factor;
    dummy.rate_exponent          = coupling.dummy.rate_exponent;
    dummy.reference_rate         = coupling.dummy.reference_rate;
    dummy.permeability_length    = feeding.permeability_length;
    dummy.kozeny_carman_constant = feeding.kozeny_carman_constant;
    dummy.cavitation_pressure    = feeding.cavitation_pressure;
    dummy.shrinkage              = feeding.shrinkage;
    dummy.tear_pore_fraction     = coupling.dummy.tear_pore_fraction;
    dummy.size                   = coupling.dummy.size;
    const macro::SolidificationPath *p = &path;
    dummy.solid_fraction = [p](const double T) { return p->solid_fraction(T); };
    return dummy;
  }
} // namespace hottear::coupling
