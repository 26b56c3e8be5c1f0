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
    p.geometry.type                 = "slab";
    p.geometry.length               = 0.1;
    p.geometry.width                = 0.1 / cells;
    p.geometry.cells_along_length   = cells;
    p.material.density              = 2700.;
    p.material.specific_heat        = 1000.;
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

namespace hottear::macro::test_scenes
{
  /**
   * The default casting: a 100 x 10 mm bar with a 20 x 20 mm feeder in a
   * 20 mm sand-like mould that loses heat to 300 K air (h = 50 W/m^2/K),
   * with a linear path 920 -> 850 K.
   */
  inline ThermalParameters
  casting(const unsigned int cells_across = 2, const double end_time = 20.)
  {
    ThermalParameters p;
    p.geometry.type                      = "casting";
    p.geometry.cells_across_width        = cells_across;
    p.mould.density                      = 1500.;
    p.mould.specific_heat                = 1000.;
    p.mould.thermal_conductivity         = 1.;
    p.initial.temperature                = 950.;
    p.initial.mould_temperature          = 300.;
    p.boundary.heat_transfer_ids         = { 0 };
    p.boundary.heat_transfer_coefficient = 50.;
    p.boundary.ambient_temperature       = 300.;
    p.time.end_time                      = end_time;
    p.time.output_interval               = end_time / 10.;
    p.output.write_fields                = false;
    p.output.probe_points                = { { 0.05, 0.005 }, { 0.01, 0.005 }, { 0.05, 0.025 } };
    return p;
  }
} // namespace hottear::macro::test_scenes

namespace hottear::macro::test_scenes
{
  /**
   * tests/macro/scenes/casting.prm: the bar with its feeder in the mould,
   * Scheil path (T_l 918 K, eutectic 850 K, T_m 933 K, k 0.13), 600 s.
   */
  inline ThermalParameters
  scheil_casting(const unsigned int cells_across = 4, const double end_time = 600.)
  {
    ThermalParameters p              = casting(cells_across, end_time);
    p.material.solidification_path   = "scheil";
    p.material.liquidus_temperature  = 918.;
    p.material.solidus_temperature   = 850.;
    p.material.melting_temperature   = 933.;
    p.material.partition_coefficient = 0.13;
    p.time.output_interval           = 60.;
    p.output.probe_points            = { { 0.05, 0.005 }, { 0.005, 0.005 }, { 0.05, 0.025 } };
    return p;
  }
} // namespace hottear::macro::test_scenes
