#include <macro/base/exceptions.h>
#include <macro/base/parameter_checks.h>
#include <macro/feeding/feeding_parameters.h>

#include <cmath>
#include <sstream>

namespace hottear::macro
{
  namespace
  {
    using namespace parameter_checks;

  } // namespace

  void
  FeedingParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    const FeedingParameters d;
    prm.enter_subsection("Feeding");
    prm.declare_entry("Enabled",
                      d.enabled ? "true" : "false",
                      Bool(),
                      "Solve the Darcy flow of the liquid feeding the mush (needs Mechanics/"
                      "Enabled for the deformation term; without it, shrinkage only)");
    prm.declare_entry("Liquid viscosity", str(d.liquid_viscosity), Double(), "mu (Pa s)");
    prm.declare_entry("Liquid density", str(d.liquid_density), Double(), "rho_l (kg/m^3)");
    prm.declare_entry("Shrinkage factor",
                      str(d.shrinkage),
                      Double(),
                      "beta = rho_s / rho_l - 1 (solidification shrinkage)");
    prm.declare_entry("Permeability length",
                      str(d.permeability_length),
                      Double(),
                      "Kozeny-Carman length lambda: secondary dendrite arm spacing or grain "
                      "size (m)");
    prm.declare_entry("Kozeny-Carman constant",
                      str(d.kozeny_carman_constant),
                      Double(),
                      "C in K = lambda^2 (1 - g_s)^3 / (C g_s^2)");
    prm.declare_entry("Feeder boundary id",
                      std::to_string(d.feeder_boundary_id),
                      Integer(0, 255),
                      "Boundary id of the metal where the feeder's liquid is at Ambient "
                      "pressure (the casting's feeder top is 1)");
    prm.declare_entry("Gravity", str(d.gravity), Double(), "Along -y (m/s^2)");
    prm.declare_entry("Ambient pressure", str(d.ambient_pressure), Double(), "Pa");
    prm.declare_entry("Cavitation pressure",
                      str(d.cavitation_pressure),
                      Double(),
                      "Liquid pressure at which a pore forms (Pa); the cavitation margin is "
                      "p - this");
    prm.declare_entry("Closed solid fraction",
                      str(d.closed_solid_fraction),
                      Double(),
                      "Cells whose mean g_s reaches it no longer let liquid through");
    prm.leave_subsection();
  }

  void
  FeedingParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Feeding");
    enabled                = prm.get_bool("Enabled");
    liquid_viscosity       = prm.get_double("Liquid viscosity");
    liquid_density         = prm.get_double("Liquid density");
    shrinkage              = prm.get_double("Shrinkage factor");
    permeability_length    = prm.get_double("Permeability length");
    kozeny_carman_constant = prm.get_double("Kozeny-Carman constant");
    feeder_boundary_id     = prm.get_integer("Feeder boundary id");
    gravity                = prm.get_double("Gravity");
    ambient_pressure       = prm.get_double("Ambient pressure");
    cavitation_pressure    = prm.get_double("Cavitation pressure");
    closed_solid_fraction  = prm.get_double("Closed solid fraction");
    prm.leave_subsection();
    check();
  }

  void
  FeedingParameters::check() const
  {
    require_positive("Feeding/Liquid viscosity", liquid_viscosity, "Pa s");
    require_positive("Feeding/Liquid density", liquid_density, "kg/m^3");
    require_positive("Feeding/Permeability length", permeability_length, "m");
    require_positive("Feeding/Kozeny-Carman constant", kozeny_carman_constant, "-");
    if (!(shrinkage >= 0.) || !std::isfinite(shrinkage))
      throw InputError("Feeding/Shrinkage factor = " + str(shrinkage) +
                       ": it must be non-negative (rho_s / rho_l - 1)");
    if (!(cavitation_pressure < ambient_pressure))
      throw InputError("Feeding/Cavitation pressure = " + str(cavitation_pressure) +
                       " is not below Feeding/Ambient pressure = " + str(ambient_pressure) +
                       " (Pa)");
    if (!(closed_solid_fraction > 0. && closed_solid_fraction <= 1.))
      throw InputError("Feeding/Closed solid fraction = " + str(closed_solid_fraction) +
                       ": it must lie in (0, 1]");
  }
} // namespace hottear::macro
