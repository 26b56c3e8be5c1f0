#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace hottear::macro
{
  /**
   * Every scene entry of the thermal casting model, in SI units. Declared
   * (with defaults, patterns and doc strings carrying the units) and parsed in
   * thermal_parameters.cc; the cross-entry checks are all in check().
   * Reference: docs/macro.md, "Scene entries".
   */
  struct ThermalParameters
  {
    struct Geometry
    {
      /** slab | casting | gmsh */
      std::string type       = "slab";
      unsigned int dimension = 2;
      /** slab: extent along x; casting: bar length (m). */
      double length = 0.1;
      /** slab: extent along y; casting: bar thickness (m). */
      double width = 0.01;
      /** 3-D only: extent along z (m). */
      double depth                    = 0.01;
      unsigned int cells_along_length = 40;
      unsigned int cells_across_width = 4;
      unsigned int global_refinement  = 0;
      double feeder_width             = 0.02;
      double feeder_height            = 0.02;
      double mould_thickness          = 0.02;
      std::string mesh_file;
    } geometry;

    /** The casting alloy (material id 0). */
    struct Material
    {
      double density                  = 2700.;
      double specific_heat            = 1000.;
      double thermal_conductivity     = 100.;
      double latent_heat              = 4.0e5;
      double liquidus_temperature     = 920.;
      double solidus_temperature      = 850.;
      std::string solidification_path = "linear";
      double melting_temperature      = 933.;
      double partition_coefficient    = 0.14;
      double eutectic_interval        = 0.5;
    } material;

    /** The mould (material id 1), no phase change. */
    struct Mould
    {
      double density              = 1500.;
      double specific_heat        = 1000.;
      double thermal_conductivity = 1.;
    } mould;

    struct InitialConditions
    {
      double temperature       = 950.;
      double mould_temperature = 300.;
    } initial;

    struct BoundaryConditions
    {
      /** slab only: temperature | heat transfer | insulated */
      std::string left_type   = "temperature";
      double left_temperature = 300.;
      std::vector<unsigned int> fixed_temperature_ids;
      double fixed_temperature = 300.;
      std::vector<unsigned int> heat_transfer_ids;
      double heat_transfer_coefficient = 1000.;
      double ambient_temperature       = 300.;
    } boundary;

    struct Time
    {
      double end_time                           = 10.;
      double output_interval                    = 1.;
      /** s; 0 = end_time (one piece). ARKode restarts at every multiple (ThermalModel::run()). */
      double macro_step = 0.;
      /** s; 0 = 1e-14 * end_time. */
      double minimum_step = 0.;
      double relative_tolerance                 = 1e-5;
      double absolute_tolerance                 = 1e-3;
      unsigned int method_order                 = 3;
      double initial_step                       = 1e-3;
      double fixed_step                         = 0.;
      unsigned int maximum_steps                = 100000;
      unsigned int maximum_nonlinear_iterations = 10;
      /** trivial | maximum order | variable order | cutoff order */
      std::string predictor = "variable order";
    } time;

    struct LinearSolver
    {
      /** auto | direct | cg-amg */
      std::string type            = "auto";
      unsigned int auto_threshold = 50000;
      double reduction            = 1e-8;
    } linear_solver;

    struct Output
    {
      bool write_fields = true;
      std::vector<std::vector<double>> probe_points;
    } output;

    /** Declares every entry (sections Geometry ... Output) into @p prm. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads the entries back and calls check(). Throws InputError. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /**
     * Value and cross-entry checks; each message names every entry involved
     * and the allowed range. Throws InputError.
     */
    void
    check() const;
  };
} // namespace hottear::macro
