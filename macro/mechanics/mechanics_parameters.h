#pragma once

#include <deal.II/base/parameter_handler.h>

#include <macro/mechanics/elasto_viscoplastic_law.h>

#include <string>
#include <vector>

namespace hottear::macro
{
  /**
   * Scene entries of the casting mechanics (sections Mechanics and Criteria),
   * SI units; declared with their doc strings in mechanics_parameters.cc,
   * cross-entry checks in check(). Reference: docs/macro.md, "Mechanics".
   */
  struct MechanicsParameters
  {
    /** Off by default: a thermal scene stays a thermal scene. */
    bool enabled = false;

    /** Solid and coherent mush (Mechanics/Solid). */
    struct Solid
    {
      NortonHoffData law;
      /** alpha at Cold temperature (1/K) and its slope d alpha / dT (1/K^2). */
      double thermal_expansion       = 2.4e-5;
      double thermal_expansion_slope = 0.;
    } solid;

    /** Mechanics/Mush. */
    struct Mush
    {
      double coherency_solid_fraction = 0.6;
      /** Numerical Newtonian viscosities of the liquid and non-coherent mush (Pa s). */
      double liquid_shear_viscosity = 1e3;
      double liquid_bulk_viscosity  = 1e3;
    } mush;

    /** Mechanics/Constraints: what holds the metal. Unlisted boundaries are traction-free. */
    struct Constraints
    {
      std::vector<unsigned int> fixed_ids;
      std::vector<unsigned int> symmetry_ids;
      std::vector<unsigned int> traction_ids;
      /** Pa, dim components. */
      std::vector<double> traction;
      /** free | ends | walls: which metal/mould interface holds the metal still. */
      std::string mould_contact = "free";
    } constraints;

    /** Mechanics/Solver. */
    struct Solver
    {
      unsigned int maximum_newton_iterations = 25;
      /** Newton stops when |residual| < tolerance * E_hot * h^(dim-1). */
      double newton_tolerance = 1e-9;
      /**
       * The shortest a cut step may get (s). The steps themselves are the
       * thermal model's Time/Macro step.
       */
      double minimum_step = 1e-3;
    } solver;

    /** Criteria/: the brittle range of solid fraction. */
    struct BrittleRange
    {
      double lower = 0.9;
      double upper = 0.99;
    } brittle_range;

    /** alpha(T), 1/K. */
    double
    thermal_expansion(const double temperature) const
    {
      return solid.thermal_expansion +
             solid.thermal_expansion_slope * (temperature - solid.law.temperature_cold);
    }

    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads the entries back and calls check(). Throws InputError. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** Value and cross-entry checks (also when not enabled), messages naming the entries. */
    void
    check() const;
  };
} // namespace hottear::macro
