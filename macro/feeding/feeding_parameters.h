#pragma once

#include <deal.II/base/parameter_handler.h>

namespace hottear::macro
{
  /**
   * Scene entries of the Darcy feeding flow (section Feeding), SI units.
   * Reference: docs/macro.md, "Feeding"; docs/theory.md, eq. F1-F4.
   */
  struct FeedingParameters
  {
    bool enabled = false;
    /** Dynamic viscosity of the liquid mu (Pa s). */
    double liquid_viscosity = 1.3e-3;
    /** rho_l (kg/m^3), for the metallostatic head. */
    double liquid_density = 2380.;
    /** beta = rho_s / rho_l - 1. */
    double shrinkage = 0.07;
    /** Kozeny-Carman length lambda (m) and constant C. */
    double permeability_length    = 50e-6;
    double kozeny_carman_constant = 180.;
    /** The boundary id through which the feeder's liquid enters (the feeder top). */
    unsigned int feeder_boundary_id = 1;
    /** m/s^2, along -y. */
    double gravity = 9.81;
    /** Pa: at the feeder top, and where the liquid cavitates. */
    double ambient_pressure    = 1.0e5;
    double cavitation_pressure = 0.98e5;
    /** Cells whose mean g_s reaches it are closed to the flow (RDG's coalescence). */
    double closed_solid_fraction = 0.98;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
    /** Throws InputError naming the entry. */
    void
    check() const;
  };
} // namespace hottear::macro
