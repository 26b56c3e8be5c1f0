#pragma once

#include <macro/thermal/thermal_parameters.h>

namespace hottear::macro::test_scenes
{
  /**
   * The Neumann slab: 0.1 m of liquid aluminium-like alloy at 950 K whose
   * left side is held at 300 K; freezing range 0.1 K around 900 K.
   */
  inline ThermalParameters
  neumann_slab(const unsigned int cells = 100, const double end_time = 10.)
  {
    ThermalParameters p;
    p.geometry.type               = "slab";
    p.geometry.length             = 0.1;
    p.geometry.width              = 0.1 / cells;
    p.geometry.cells_along_length = cells;
    p.material.density            = 2700.;
    p.material.specific_heat      = 1000.;
    p.material.thermal_conductivity = 100.;
    p.material.latent_heat          = 4.0e5;
    p.material.liquidus_temperature = 900.05;
    p.material.solidus_temperature  = 899.95;
    p.initial.temperature           = 950.;
    p.boundary.left_type            = "temperature";
    p.boundary.left_temperature     = 300.;
    p.time.end_time                 = end_time;
    p.time.output_interval          = 1.;
    p.time.relative_tolerance       = 1e-5;
    p.time.absolute_tolerance       = 1e-3;
    p.output.write_fields           = false;
    return p;
  }
} // namespace hottear::macro::test_scenes
