#include <deal.II/base/utilities.h>

#include <macro/base/exceptions.h>
#include <macro/base/parameter_checks.h>
#include <macro/thermal/thermal_parameters.h>

#include <algorithm>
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


    std::string
    str(const std::vector<unsigned int> &ids)
    {
      std::string out;
      for (const unsigned int id : ids)
        out += (out.empty() ? "" : ", ") + std::to_string(id);
      return out;
    }


    /** "x,y; x,y" -> points. */
    std::vector<std::vector<double>>
    parse_points(const std::string &text)
    {
      std::vector<std::vector<double>> points;
      for (const std::string &point : dealii::Utilities::split_string_list(text, ';'))
      {
        if (point.empty())
          continue;
        std::vector<double> coordinates;
        for (const std::string &value : dealii::Utilities::split_string_list(point, ','))
        {
          try
          {
            coordinates.push_back(dealii::Utilities::string_to_double(value));
          }
          catch (...)
          {
            throw InputError("Output/Probe points: \"" + point +
                             "\" is not a point; write x,y (or x,y,z) and separate "
                             "points by ';'");
          }
        }
        points.push_back(coordinates);
      }
      return points;
    }


  } // namespace

  void
  ThermalParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    const ThermalParameters d;
    prm.enter_subsection("Geometry");
    {
      prm.declare_entry("Type",
                        d.geometry.type,
                        Selection("slab|casting|gmsh"),
                        "slab: rectangle [0,Length]x[0,Width] cooled from the left side "
                        "(boundary ids 0 left, 1 right, 2 bottom, 3 top); casting: a bar "
                        "(Length x Width) with a feeder on top at mid-length, embedded in a "
                        "mould (material id 1) of thickness Mould thickness (boundary id 0 "
                        "the outer mould surface, 1 the feeder top); gmsh: read Mesh file");
      prm.declare_entry("Dimension", "2", Integer(2, 3), "Space dimension");
      prm.declare_entry("Length",
                        str(d.geometry.length),
                        Double(),
                        "slab: extent along x; casting: bar length (m)");
      prm.declare_entry("Width",
                        str(d.geometry.width),
                        Double(),
                        "slab: extent along y; casting: bar thickness (m)");
      prm.declare_entry("Depth", str(d.geometry.depth), Double(), "3-D only: extent along z (m)");
      prm.declare_entry("Cells along length",
                        std::to_string(d.geometry.cells_along_length),
                        Integer(1),
                        "slab: number of cells along x before global refinement (cells are "
                        "kept close to square)");
      prm.declare_entry("Cells across width",
                        std::to_string(d.geometry.cells_across_width),
                        Integer(1),
                        "casting: number of cells across the bar thickness before global "
                        "refinement; the cell size is Width / this");
      prm.declare_entry("Global refinement",
                        std::to_string(d.geometry.global_refinement),
                        Integer(0, 12),
                        "Number of uniform refinements of the generated or imported mesh");
      prm.declare_entry(
          "Feeder width", str(d.geometry.feeder_width), Double(), "casting: feeder width (m)");
      prm.declare_entry("Feeder height",
                        str(d.geometry.feeder_height),
                        Double(),
                        "casting: feeder height above the bar (m)");
      prm.declare_entry("Mould thickness",
                        str(d.geometry.mould_thickness),
                        Double(),
                        "casting: mould wall thickness around the metal (m)");
      prm.declare_entry("Mesh file",
                        "",
                        Anything(),
                        "gmsh: .msh file; physical volume (surface in 2-D) 1 (or untagged) = "
                        "metal, 2 = mould (tags 0 and 1 together are refused as ambiguous); "
                        "physical lines/surfaces = boundary ids");
    }
    prm.leave_subsection();

    prm.enter_subsection("Material");
    {
      prm.declare_entry("Density", str(d.material.density), Double(), "Alloy density (kg/m^3)");
      prm.declare_entry(
          "Specific heat", str(d.material.specific_heat), Double(), "Alloy specific heat (J/kg/K)");
      prm.declare_entry("Thermal conductivity",
                        str(d.material.thermal_conductivity),
                        Double(),
                        "Alloy thermal conductivity (W/m/K)");
      prm.declare_entry("Latent heat",
                        str(d.material.latent_heat),
                        Double(),
                        "Latent heat of fusion (J/kg); 0 = no phase change");
      prm.declare_entry(
          "Liquidus temperature", str(d.material.liquidus_temperature), Double(), "Liquidus (K)");
      prm.declare_entry("Solidus temperature",
                        str(d.material.solidus_temperature),
                        Double(),
                        "Solidus, or eutectic temperature for scheil/lever/micro (K)");
      prm.declare_entry("Solidification path",
                        d.material.solidification_path,
                        Selection("linear|scheil|lever|micro"),
                        "g_s(T): linear between liquidus and solidus, scheil or lever for a "
                        "binary alloy; micro = the path of micro's RVE solidification "
                        "(back-diffusion per triangle of a Voronoi RVE) cooled at Micro "
                        "path/Cooling rate, computed by hottear cast before the run and "
                        "written to path.csv");
      prm.declare_entry("Melting temperature",
                        str(d.material.melting_temperature),
                        Double(),
                        "scheil/lever/micro: melting temperature of the pure solvent (K)");
      prm.declare_entry("Partition coefficient",
                        str(d.material.partition_coefficient),
                        Double(),
                        "scheil/lever/micro: solute partition coefficient k, in (0,1)");
      prm.declare_entry("Eutectic interval",
                        str(d.material.eutectic_interval),
                        Double(),
                        "scheil/lever/micro: the liquid left at the solidus (the eutectic) "
                        "solidifies linearly over [solidus, solidus + this] (K)");
    }
    prm.leave_subsection();

    prm.enter_subsection("Mould");
    {
      prm.declare_entry("Density", str(d.mould.density), Double(), "Mould density (kg/m^3)");
      prm.declare_entry(
          "Specific heat", str(d.mould.specific_heat), Double(), "Mould specific heat (J/kg/K)");
      prm.declare_entry("Thermal conductivity",
                        str(d.mould.thermal_conductivity),
                        Double(),
                        "Mould thermal conductivity (W/m/K)");
    }
    prm.leave_subsection();

    prm.enter_subsection("Initial conditions");
    {
      prm.declare_entry(
          "Temperature", str(d.initial.temperature), Double(), "Initial metal temperature (K)");
      prm.declare_entry("Mould temperature",
                        str(d.initial.mould_temperature),
                        Double(),
                        "Initial mould temperature (K)");
    }
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    {
      prm.declare_entry("Left type",
                        d.boundary.left_type,
                        Selection("temperature|heat transfer|insulated"),
                        "slab: condition on the left side x = 0 (boundary id 0); heat transfer "
                        "uses Heat transfer coefficient and Ambient temperature");
      prm.declare_entry("Left temperature",
                        str(d.boundary.left_temperature),
                        Double(),
                        "slab: fixed temperature of the left side (K)");
      prm.declare_entry("Fixed temperature boundary ids",
                        "",
                        List(Integer(0, 255)),
                        "Boundary ids held at Fixed temperature (in addition to the slab's "
                        "left side)");
      prm.declare_entry("Fixed temperature",
                        str(d.boundary.fixed_temperature),
                        Double(),
                        "Temperature of the fixed-temperature boundary ids (K)");
      prm.declare_entry("Heat transfer boundary ids",
                        "",
                        List(Integer(0, 255)),
                        "Boundary ids losing heat as h (T - T_ambient); default for casting: 0 "
                        "(set it explicitly to override); all other boundaries are insulated");
      prm.declare_entry("Heat transfer coefficient",
                        str(d.boundary.heat_transfer_coefficient),
                        Double(),
                        "h (W/m^2/K)");
      prm.declare_entry(
          "Ambient temperature", str(d.boundary.ambient_temperature), Double(), "T_ambient (K)");
    }
    prm.leave_subsection();

    prm.enter_subsection("Time");
    {
      prm.declare_entry("End time", str(d.time.end_time), Double(), "Simulated time (s)");
      prm.declare_entry("Output interval",
                        str(d.time.output_interval),
                        Double(),
                        "Time between output steps (s). Output only observes: it never changes "
                        "the solution (inside a macro step ARKode's dense output is written)");
      prm.declare_entry("Macro step",
                        "0",
                        Double(),
                        "Interval (s) of the macro steps of a run: ARKode restarts afresh at every "
                        "multiple of it (the solution depends on it, bit for bit, and on nothing "
                        "of the output schedule); 0 = one piece from 0 to End time");
      prm.declare_entry("Minimum step",
                        "0",
                        Double(),
                        "Smallest step ARKode may take (s); a step that would need less ends the "
                        "run with an error; 0 = 1e-14 x End time");
      prm.declare_entry("Relative tolerance",
                        str(d.time.relative_tolerance),
                        Double(),
                        "ARKode relative tolerance");
      prm.declare_entry("Absolute tolerance",
                        str(d.time.absolute_tolerance),
                        Double(),
                        "ARKode absolute tolerance on the enthalpy temperature (K)");
      prm.declare_entry("Method order",
                        std::to_string(d.time.method_order),
                        Integer(2, 5),
                        "Order of ARKode's DIRK method");
      prm.declare_entry(
          "Initial step", str(d.time.initial_step), Double(), "First time step tried (s)");
      prm.declare_entry("Fixed step",
                        "0",
                        Double(),
                        "0: adaptive steps; > 0: fixed step size (s), no error control");
      prm.declare_entry("Maximum steps",
                        std::to_string(d.time.maximum_steps),
                        Integer(1),
                        "Maximum number of time steps per macro step");
      prm.declare_entry("Maximum nonlinear iterations",
                        std::to_string(d.time.maximum_nonlinear_iterations),
                        Integer(1, 100),
                        "Newton iterations per stage before the step is retried");
      prm.declare_entry("Predictor",
                        d.time.predictor,
                        Selection("trivial|maximum order|variable order|cutoff order"),
                        "ARKode's initial guess for the Newton iterations of each stage: "
                        "trivial (the last step's solution) or interpolants of the last step "
                        "(maximum/variable/cutoff order); variable order halves the Newton "
                        "failures on castings (docs/macro.md)");
    }
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    {
      prm.declare_entry("Type",
                        d.linear_solver.type,
                        Selection("auto|direct|cg-amg"),
                        "Newton systems: direct (Amesos KLU), cg-amg (CG preconditioned by "
                        "Trilinos ML), auto = direct below Auto threshold unknowns");
      prm.declare_entry("Auto threshold",
                        std::to_string(d.linear_solver.auto_threshold),
                        Integer(1),
                        "auto: unknowns from which cg-amg is used");
      prm.declare_entry("Reduction",
                        str(d.linear_solver.reduction),
                        Double(),
                        "cg-amg: relative residual reduction");
    }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    {
      prm.declare_entry("Write fields", "true", Bool(), "Write VTU/PVD fields at each output step");
      prm.declare_entry("Probe points",
                        "",
                        Anything(),
                        "Points (m) whose temperature and solid fraction go to probes.csv: "
                        "\"x,y; x,y\" (x,y,z in 3-D)");
    }
    prm.leave_subsection();
  }

  void
  ThermalParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    geometry.type               = prm.get("Type");
    geometry.dimension          = prm.get_integer("Dimension");
    geometry.length             = prm.get_double("Length");
    geometry.width              = prm.get_double("Width");
    geometry.depth              = prm.get_double("Depth");
    geometry.cells_along_length = prm.get_integer("Cells along length");
    geometry.cells_across_width = prm.get_integer("Cells across width");
    geometry.global_refinement  = prm.get_integer("Global refinement");
    geometry.feeder_width       = prm.get_double("Feeder width");
    geometry.feeder_height      = prm.get_double("Feeder height");
    geometry.mould_thickness    = prm.get_double("Mould thickness");
    geometry.mesh_file          = prm.get("Mesh file");
    prm.leave_subsection();

    prm.enter_subsection("Material");
    material.density               = prm.get_double("Density");
    material.specific_heat         = prm.get_double("Specific heat");
    material.thermal_conductivity  = prm.get_double("Thermal conductivity");
    material.latent_heat           = prm.get_double("Latent heat");
    material.liquidus_temperature  = prm.get_double("Liquidus temperature");
    material.solidus_temperature   = prm.get_double("Solidus temperature");
    material.solidification_path   = prm.get("Solidification path");
    material.melting_temperature   = prm.get_double("Melting temperature");
    material.partition_coefficient = prm.get_double("Partition coefficient");
    material.eutectic_interval     = prm.get_double("Eutectic interval");
    prm.leave_subsection();

    prm.enter_subsection("Mould");
    mould.density              = prm.get_double("Density");
    mould.specific_heat        = prm.get_double("Specific heat");
    mould.thermal_conductivity = prm.get_double("Thermal conductivity");
    prm.leave_subsection();

    prm.enter_subsection("Initial conditions");
    initial.temperature       = prm.get_double("Temperature");
    initial.mould_temperature = prm.get_double("Mould temperature");
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    boundary.left_type                 = prm.get("Left type");
    boundary.left_temperature          = prm.get_double("Left temperature");
    boundary.fixed_temperature_ids     = parse_ids(prm.get("Fixed temperature boundary ids"));
    boundary.fixed_temperature         = prm.get_double("Fixed temperature");
    boundary.heat_transfer_ids         = parse_ids(prm.get("Heat transfer boundary ids"));
    boundary.heat_transfer_coefficient = prm.get_double("Heat transfer coefficient");
    boundary.ambient_temperature       = prm.get_double("Ambient temperature");
    if (geometry.type == "casting" && boundary.heat_transfer_ids.empty() &&
        boundary.fixed_temperature_ids.empty())
      boundary.heat_transfer_ids = { 0 };
    prm.leave_subsection();

    prm.enter_subsection("Time");
    time.end_time                     = prm.get_double("End time");
    time.output_interval              = prm.get_double("Output interval");
    time.macro_step                   = prm.get_double("Macro step");
    time.minimum_step                 = prm.get_double("Minimum step");
    time.relative_tolerance           = prm.get_double("Relative tolerance");
    time.absolute_tolerance           = prm.get_double("Absolute tolerance");
    time.method_order                 = prm.get_integer("Method order");
    time.initial_step                 = prm.get_double("Initial step");
    time.fixed_step                   = prm.get_double("Fixed step");
    time.maximum_steps                = prm.get_integer("Maximum steps");
    time.maximum_nonlinear_iterations = prm.get_integer("Maximum nonlinear iterations");
    time.predictor                    = prm.get("Predictor");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    linear_solver.type           = prm.get("Type");
    linear_solver.auto_threshold = prm.get_integer("Auto threshold");
    linear_solver.reduction      = prm.get_double("Reduction");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    output.write_fields = prm.get_bool("Write fields");
    output.probe_points = parse_points(prm.get("Probe points"));
    prm.leave_subsection();

    check();
  }

  void
  ThermalParameters::check() const
  {
    require_positive("Geometry/Length", geometry.length, "m");
    require_positive("Geometry/Width", geometry.width, "m");
    if (geometry.dimension == 3)
      require_positive("Geometry/Depth", geometry.depth, "m");
    if (geometry.type == "casting")
    {
      require_positive("Geometry/Feeder width", geometry.feeder_width, "m");
      require_non_negative("Geometry/Feeder height", geometry.feeder_height, "m");
      require_positive("Geometry/Mould thickness", geometry.mould_thickness, "m");
      if (geometry.feeder_width > geometry.length)
        throw InputError("Geometry/Feeder width = " + str(geometry.feeder_width) +
                         " exceeds Geometry/Length = " + str(geometry.length) +
                         ": the feeder must sit on the bar");
    }
    if (geometry.type == "gmsh" && geometry.mesh_file.empty())
      throw InputError("Geometry/Mesh file is empty: Geometry/Type = gmsh needs a .msh file");

    require_positive("Material/Density", material.density, "kg/m^3");
    require_positive("Material/Specific heat", material.specific_heat, "J/kg/K");
    require_positive("Material/Thermal conductivity", material.thermal_conductivity, "W/m/K");
    require_non_negative("Material/Latent heat", material.latent_heat, "J/kg");
    if (!(material.solidus_temperature < material.liquidus_temperature))
      throw InputError(
          "Material/Solidus temperature = " + str(material.solidus_temperature) +
          " is not below Material/Liquidus temperature = " + str(material.liquidus_temperature) +
          ": the freezing range must be positive (use a small range, e.g. 0.1 K, "
          "for a pure metal)");
    require_positive("Mould/Density", mould.density, "kg/m^3");
    require_positive("Mould/Specific heat", mould.specific_heat, "J/kg/K");
    require_positive("Mould/Thermal conductivity", mould.thermal_conductivity, "W/m/K");

    for (const unsigned int id : boundary.fixed_temperature_ids)
      if (std::find(boundary.heat_transfer_ids.begin(), boundary.heat_transfer_ids.end(), id) !=
          boundary.heat_transfer_ids.end())
        throw InputError("Boundary conditions/Fixed temperature boundary ids = " +
                         str(boundary.fixed_temperature_ids) +
                         " and Boundary conditions/Heat transfer boundary ids = " +
                         str(boundary.heat_transfer_ids) + " both contain id " +
                         std::to_string(id) + ": give each boundary one condition");
    if (geometry.type == "slab" && boundary.left_type != "insulated")
      for (const auto *list : { &boundary.fixed_temperature_ids, &boundary.heat_transfer_ids })
        if (std::find(list->begin(), list->end(), 0u) != list->end())
          throw InputError("Boundary conditions/Left type = " + boundary.left_type +
                           " already sets the slab's left side (boundary id 0): remove 0 from "
                           "the boundary id lists");
    require_non_negative("Boundary conditions/Heat transfer coefficient",
                         boundary.heat_transfer_coefficient,
                         "W/m^2/K");

    require_positive("Time/End time", time.end_time, "s");
    require_positive("Time/Output interval", time.output_interval, "s");
    require_non_negative("Time/Macro step", time.macro_step, "s");
    require_non_negative("Time/Minimum step", time.minimum_step, "s");
    if (!(time.relative_tolerance > 0. && time.relative_tolerance < 1.))
      throw InputError("Time/Relative tolerance = " + str(time.relative_tolerance) +
                       ": it must lie in (0, 1), e.g. 1e-5");
    require_positive("Time/Absolute tolerance", time.absolute_tolerance, "K");
    require_positive("Time/Initial step", time.initial_step, "s");
    require_non_negative("Time/Fixed step", time.fixed_step, "s");
    if (!(linear_solver.reduction > 0. && linear_solver.reduction < 1.))
      throw InputError("Linear solver/Reduction = " + str(linear_solver.reduction) +
                       ": it must lie in (0, 1)");

    for (const auto &point : output.probe_points)
      if (point.size() != geometry.dimension)
        throw InputError(
            "Output/Probe points: a point has " + std::to_string(point.size()) +
            " coordinates but Geometry/Dimension = " + std::to_string(geometry.dimension));
  }
} // namespace hottear::macro
