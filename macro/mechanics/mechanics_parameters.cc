#include <deal.II/base/utilities.h>

#include <macro/base/exceptions.h>
#include <macro/base/parameter_checks.h>
#include <macro/mechanics/mechanics_parameters.h>

#include <cmath>
#include <sstream>

namespace hottear::macro
{
  namespace
  {
    using namespace parameter_checks;
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::List;
    using dealii::Patterns::Selection;





  } // namespace

  void
  MechanicsParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    const MechanicsParameters d;
    prm.enter_subsection("Mechanics");
    prm.declare_entry("Enabled",
                      d.enabled ? "true" : "false",
                      Bool(),
                      "Solve the quasi-static momentum balance of the metal (plane strain "
                      "in 2-D) staggered with the thermal model");
    prm.enter_subsection("Solid");
    {
      const auto &law = d.solid.law;
      prm.declare_entry("Young modulus cold",
                        str(law.young_modulus_cold),
                        Double(),
                        "E at Cold temperature (Pa); E is linear in T up to Hot temperature");
      prm.declare_entry("Young modulus hot",
                        str(law.young_modulus_hot),
                        Double(),
                        "E at and above Hot temperature (Pa)");
      prm.declare_entry("Cold temperature", str(law.temperature_cold), Double(), "K");
      prm.declare_entry("Hot temperature",
                        str(law.temperature_hot),
                        Double(),
                        "K (near the solidus: E, the coherent mush's modulus, stays at Young "
                        "modulus hot above it)");
      prm.declare_entry("Poisson ratio", str(law.poisson_ratio), Double(), "In (-1, 0.5)");
      prm.declare_entry("Norton prefactor",
                        str(law.norton_prefactor),
                        Double(),
                        "A_0 of the creep rate A_0 exp(-Q/RT) sigma_eq^n (Pa^-n/s)");
      prm.declare_entry("Activation energy", str(law.activation_energy), Double(), "Q (J/mol)");
      prm.declare_entry("Norton exponent", str(law.norton_exponent), Double(), "n (>= 1)");
      prm.declare_entry("Thermal expansion",
                        str(d.solid.thermal_expansion),
                        Double(),
                        "Linear thermal expansion coefficient alpha at Cold temperature (1/K)");
      prm.declare_entry("Thermal expansion slope",
                        str(d.solid.thermal_expansion_slope),
                        Double(),
                        "d alpha / dT (1/K^2): alpha(T) = alpha + slope (T - Cold temperature)");
    }
    prm.leave_subsection();
    prm.enter_subsection("Mush");
    {
      prm.declare_entry("Coherency solid fraction",
                        str(d.mush.coherency_solid_fraction),
                        Double(),
                        "Above it the mush is a coherent solid skeleton (Solid law, thermal "
                        "strain); below it, and in the liquid, the Newtonian numerical law");
      prm.declare_entry("Liquid shear viscosity",
                        str(d.mush.liquid_shear_viscosity),
                        Double(),
                        "Numerical shear viscosity of liquid and non-coherent mush (Pa s)");
      prm.declare_entry("Liquid bulk viscosity",
                        str(d.mush.liquid_bulk_viscosity),
                        Double(),
                        "Numerical bulk viscosity of liquid and non-coherent mush (Pa s)");
    }
    prm.leave_subsection();
    prm.enter_subsection("Constraints");
    {
      prm.declare_entry("Fixed boundary ids",
                        "",
                        List(Integer(0, 255)),
                        "Boundary ids of the metal where the displacement is zero");
      prm.declare_entry("Symmetry boundary ids",
                        "",
                        List(Integer(0, 255)),
                        "Boundary ids of the metal where the normal displacement is zero "
                        "(faces normal to x, y or z)");
      prm.declare_entry("Traction boundary ids",
                        "",
                        List(Integer(0, 255)),
                        "Boundary ids of the metal loaded by Traction; every other metal "
                        "boundary is traction-free");
      prm.declare_entry("Traction", "", List(Double()), "Traction vector (Pa), dim components");
      prm.declare_entry("Mould contact",
                        d.constraints.mould_contact,
                        Selection("free|ends|walls"),
                        "free: the mould does not hold the metal; ends: the metal/mould "
                        "interfaces normal to x (the bar's ends) are fixed (the hot-tear "
                        "test: the mould holds the bar at both ends); walls: every "
                        "metal/mould interface is fixed");
    }
    prm.leave_subsection();
    prm.enter_subsection("Solver");
    {
      prm.declare_entry("Maximum Newton iterations",
                        std::to_string(d.solver.maximum_newton_iterations),
                        Integer(1),
                        "Per mechanics step; a step that does not converge is cut");
      prm.declare_entry("Newton tolerance",
                        str(d.solver.newton_tolerance),
                        Double(),
                        "Converged when the residual is below it times E_hot h^(dim-1)");
      prm.declare_entry("Minimum step",
                        str(d.solver.minimum_step),
                        Double(),
                        "A failed mechanics step rejects its thermal step too; both are redone "
                        "with half the step, down to this length (s), then the run stops. The "
                        "steps are Time/Macro step");
    }
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Criteria");
    prm.declare_entry("Brittle range lower solid fraction",
                      str(d.brittle_range.lower),
                      Double(),
                      "Tensile strain is accumulated while g_s is in [lower, upper]");
    prm.declare_entry("Brittle range upper solid fraction",
                      str(d.brittle_range.upper),
                      Double(),
                      "Upper end of the brittle range");
    prm.leave_subsection();
  }

  void
  MechanicsParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mechanics");
    enabled = prm.get_bool("Enabled");
    prm.enter_subsection("Solid");
    {
      auto &law                       = solid.law;
      law.young_modulus_cold          = prm.get_double("Young modulus cold");
      law.young_modulus_hot           = prm.get_double("Young modulus hot");
      law.temperature_cold            = prm.get_double("Cold temperature");
      law.temperature_hot             = prm.get_double("Hot temperature");
      law.poisson_ratio               = prm.get_double("Poisson ratio");
      law.norton_prefactor            = prm.get_double("Norton prefactor");
      law.activation_energy           = prm.get_double("Activation energy");
      law.norton_exponent             = prm.get_double("Norton exponent");
      solid.thermal_expansion         = prm.get_double("Thermal expansion");
      solid.thermal_expansion_slope   = prm.get_double("Thermal expansion slope");
    }
    prm.leave_subsection();
    prm.enter_subsection("Mush");
    mush.coherency_solid_fraction = prm.get_double("Coherency solid fraction");
    mush.liquid_shear_viscosity   = prm.get_double("Liquid shear viscosity");
    mush.liquid_bulk_viscosity    = prm.get_double("Liquid bulk viscosity");
    prm.leave_subsection();
    prm.enter_subsection("Constraints");
    constraints.fixed_ids    = parse_ids(prm.get("Fixed boundary ids"));
    constraints.symmetry_ids = parse_ids(prm.get("Symmetry boundary ids"));
    constraints.traction_ids = parse_ids(prm.get("Traction boundary ids"));
    constraints.traction     = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Traction")));
    constraints.mould_contact = prm.get("Mould contact");
    prm.leave_subsection();
    prm.enter_subsection("Solver");
    solver.maximum_newton_iterations = prm.get_integer("Maximum Newton iterations");
    solver.newton_tolerance          = prm.get_double("Newton tolerance");
    solver.minimum_step              = prm.get_double("Minimum step");
    prm.leave_subsection();
    prm.leave_subsection();
    prm.enter_subsection("Criteria");
    brittle_range.lower = prm.get_double("Brittle range lower solid fraction");
    brittle_range.upper = prm.get_double("Brittle range upper solid fraction");
    prm.leave_subsection();
    check();
  }

  void
  MechanicsParameters::check() const
  {
    const auto &law = solid.law;
    require_positive("Mechanics/Solid/Young modulus cold", law.young_modulus_cold, "Pa");
    require_positive("Mechanics/Solid/Young modulus hot", law.young_modulus_hot, "Pa");
    if (!(law.temperature_cold < law.temperature_hot))
      throw InputError("Mechanics/Solid/Cold temperature = " + str(law.temperature_cold) +
                       " is not below Mechanics/Solid/Hot temperature = " +
                       str(law.temperature_hot) + " (K)");
    if (!(law.poisson_ratio > -1. && law.poisson_ratio < 0.5))
      throw InputError("Mechanics/Solid/Poisson ratio = " + str(law.poisson_ratio) +
                       ": it must lie in (-1, 0.5) (0.5 is incompressible, which the "
                       "displacement formulation cannot represent)");
    require_positive("Mechanics/Solid/Norton prefactor", law.norton_prefactor, "Pa^-n/s");
    require_non_negative("Mechanics/Solid/Activation energy", law.activation_energy, "J/mol");
    if (!(law.norton_exponent >= 1.) || !std::isfinite(law.norton_exponent))
      throw InputError("Mechanics/Solid/Norton exponent = " + str(law.norton_exponent) +
                       ": it must be at least 1 (1 is Newtonian creep)");
    require_non_negative("Mechanics/Solid/Thermal expansion", solid.thermal_expansion, "1/K");
    require_fraction("Mechanics/Mush/Coherency solid fraction", mush.coherency_solid_fraction);
    require_positive("Mechanics/Mush/Liquid shear viscosity", mush.liquid_shear_viscosity, "Pa s");
    require_positive("Mechanics/Mush/Liquid bulk viscosity", mush.liquid_bulk_viscosity, "Pa s");
    require_positive("Mechanics/Solver/Newton tolerance", solver.newton_tolerance, "-");
    require_positive("Mechanics/Solver/Minimum step", solver.minimum_step, "s");
    if (!(brittle_range.lower > 0. && brittle_range.lower < brittle_range.upper &&
          brittle_range.upper <= 1.))
      throw InputError("Criteria/Brittle range lower solid fraction = " + str(brittle_range.lower) +
                       " and Criteria/Brittle range upper solid fraction = " +
                       str(brittle_range.upper) +
                       ": they must satisfy 0 < lower < upper <= 1 (out of order?)");
    if (!constraints.traction_ids.empty() && constraints.traction.empty())
      throw InputError("Mechanics/Constraints/Traction is empty but Mechanics/Constraints/"
                       "Traction boundary ids is not: give the traction vector (Pa)");
  }
} // namespace hottear::macro
