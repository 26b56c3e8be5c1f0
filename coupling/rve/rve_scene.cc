#include <deal.II/base/parameter_handler.h>

#include <micro/base/exceptions.h>
#include <micro/base/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>
#include <string>

#include <coupling/rve/rve_scene.h>
#include <coupling/rve/sweep.h>
#include <coupling/scene/scene_io.h>

namespace hottear::coupling
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::FileName;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    using micro::format_number;

    /**
     * Load/Case = macro: the strain rate tensor's three components, the
     * periodic box, the random nuclei the state file records. @p fail
     * throws the scene's error.
     */
    template <typename Fail>
    void
    check_macro_entries(RveScene &result, const std::string &tensor, const Fail &fail)
    {
      std::vector<double> values;
      std::string item;
      std::stringstream list(tensor);
      while (std::getline(list, item, ','))
      {
        const std::size_t first = item.find_first_not_of(" \t"), last = item.find_last_not_of(" \t");
        const std::string word  = first == std::string::npos ? "" : item.substr(first, last - first + 1);
        std::size_t used        = 0;
        double value            = 0;
        try
        {
          value = std::stod(word, &used);
        }
        catch (const std::exception &)
        {
          used = 0;
        }
        if (word.empty() || used != word.size() || !std::isfinite(value))
          fail("Load/Strain rate tensor = " + tensor + ": '" + word +
               "' is not a number (give D_xx, D_yy, D_xy in 1/s, separated by commas).");
        values.push_back(value);
      }
      if (values.size() != 3)
        fail("Load/Strain rate tensor = " + tensor + ": it needs three components D_xx, D_yy, D_xy "
             "(1/s, separated by commas); it has " + std::to_string(values.size()) + ".");
      result.macro.strain_rate = { { values[0], values[1], values[2] } };
      const double norm        = std::sqrt(values[0] * values[0] + values[1] * values[1] +
                                    2 * values[2] * values[2]);
      if (!(norm > 0))
        fail("Load/Strain rate tensor = " + tensor + ": |D| = 0, nothing moves; give a non-zero rate.");
      if (!result.tension.ideal_feeding &&
          std::abs(values[0] - values[1]) + 2 * std::abs(values[2]) == 0)
        fail("Load/Strain rate tensor = " + tensor + " is purely volumetric and Load/Feeding = none "
             "(undrained) imposes only its deviatoric part: nothing moves; use Load/Feeding = ideal.");
      if (result.feeding_both)
        fail("Load/Feeding = both runs the tension test twice; Load/Case = macro takes ideal "
             "(drained) or none (undrained).");
      if (result.boundary != micro::BoundaryKind::periodic)
        fail("Load/Case = macro needs Microstructure/Boundary = periodic: the strain rate tensor "
             "acts through the periodic sides, and a box RVE cannot be made periodic (box RVEs "
             "under a macroscopic load are not implemented).");
      if (!result.nuclei_file.empty())
        fail("Load/Case = macro draws its nuclei from Microstructure/Number of grains and Seed "
             "(the state file records them): Microstructure/Nuclei file = " + result.nuclei_file +
             " is not supported.");
      if (result.tension.cavitation)
        fail("Load/Cavitation = true is not supported with Load/Case = macro: pore nucleation "
             "under a macroscopic load is not implemented (a film below its cavitation pressure "
             "tears the RVE instead).");
      if (!(result.macro.strain_increment > 0))
        fail("Load/Macro strain increment = " + format_number(result.macro.strain_increment) +
             ": it must be positive.");
      if (!(result.tension.final_strain > 0))
        fail("Load/Final strain = " + format_number(result.tension.final_strain) +
             ": it must be positive.");
    }
  } // namespace

  void
  declare_rve_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Output directory",
                      "rve-output",
                      dealii::Patterns::Anything(),
                      "Directory for every file of the run (created if missing).");

    prm.enter_subsection("Microstructure");
    prm.declare_entry("Number of grains",
                      "200",
                      Integer(1),
                      "Number N of grains (random nuclei). Unused with a nuclei file.");
    prm.declare_entry("Mean grain diameter",
                      "100e-6",
                      Double(0),
                      "Mean grain diameter D_av in m (> 0); the square box edge L_V follows "
                      "from L_V^2 = N pi D_av^2 / 4.");
    prm.declare_entry("Minimum separation",
                      "0.3",
                      Double(0, 1),
                      "Hard-core minimum distance between random nuclei, as a fraction of "
                      "D_av, in [0, 1).");
    prm.declare_entry("Seed",
                      "1",
                      Integer(0),
                      "Seed of the random nuclei and grain orientations; the same seed gives the "
                      "same RVE bit for bit.");
    prm.declare_entry("Nuclei file",
                      "",
                      dealii::Patterns::Anything(),
                      "CSV file of nucleus positions x,y in m (one per line, optional header), "
                      "relative to the scene file. "
                      "When set, Box width and Box height are required.");
    prm.declare_entry("Box width",
                      "0",
                      Double(0),
                      "Box width in m for a nuclei file (the box is [0, width] x [0, height]).");
    prm.declare_entry("Box height", "0", Double(0), "Box height in m for a nuclei file.");
    prm.declare_entry("Boundary",
                      "box",
                      Selection("box|periodic"),
                      "box: cells clipped to the box sides; periodic: opposite sides identified "
                      "(square box).");
    prm.declare_entry("Edge tolerance",
                      "1e-9",
                      Double(0, 1e-2),
                      "Voronoi edges shorter than this fraction of the nucleus spacing are "
                      "contracted (co-circular nuclei share one vertex).");
    prm.leave_subsection();

    prm.enter_subsection("Solidification");
    prm.declare_entry("Model",
                      "back-diffusion",
                      Selection("uniform|scheil|lever|back-diffusion"),
                      "uniform: every elementary triangle at the same solid fraction (no cooling); scheil, "
                      "lever, back-diffusion: the RVE cools from the liquidus and each triangle solidifies "
                      "with no, complete or finite diffusion in the solid (docs/solidification.md).");
    prm.declare_entry("Solid fraction",
                      "0.92",
                      Double(0, 1),
                      "uniform: the solid fraction g of every triangle; otherwise the RVE's mean solid "
                      "fraction at which cooling stops and the load case runs, in (0, 1).");
    prm.declare_entry("Cooling rate", "-1", Double(), "dT/dt in K/s while the RVE cools (< 0).");
    prm.declare_entry("Temperature step",
                      "1",
                      Double(0),
                      "Temperature change per recorded cooling step in K (> 0); each triangle sub-steps "
                      "within it as its accuracy needs.");
    prm.declare_entry("Record permeability",
                      "false",
                      Bool(),
                      "Compute K_xx and K_yy (grains fixed) at every cooling step into solidification.csv.");
    prm.declare_entry("Solidify during load",
                      "false",
                      Bool(),
                      "Tension: keep cooling at the cooling rate while the RVE is pulled (new solid, "
                      "coalescence, shrinkage flow every step) instead of freezing the structure at the "
                      "solid fraction.");
    prm.declare_entry("Partition coefficient", "0.17", Double(0, 1), "k = c_s/c_l at the interface, in (0, 1).");
    prm.declare_entry("Liquidus slope", "-3.4", Double(), "m in K/wt% (< 0).");
    prm.declare_entry("Nominal composition", "1.0", Double(0), "c_0 in wt% (> 0).");
    prm.declare_entry("Melting temperature", "933.5", Double(0), "T_m of the pure solvent in K.");
    prm.declare_entry("Eutectic temperature", "821", Double(0), "T_E in K; the remaining liquid turns eutectic there.");
    prm.declare_entry("Solid diffusivity", "3e-13", Double(0), "D_s in m^2/s (>= 0; 0 = Scheil).");
    prm.declare_entry("Solid-liquid energy", "0.16", Double(0), "gamma_sl in J/m^2.");
    prm.declare_entry("Entropy of fusion", "1.1e6", Double(0), "Delta S_f in J/(m^3 K).");
    prm.declare_entry("Shrinkage", "0.07", Double(0, 1), "beta = rho_s/rho_l - 1.");
    prm.declare_entry(
        "Gibbs-Thomson coefficient",
        "2.4e-7",
        Double(0),
        "Gamma in K m: a solid of curvature radius r melts Gamma/r below the flat liquidus "
        "(corner rounding).");
    prm.declare_entry(
        "Corner rounding",
        "false",
        Bool(),
        "Replace the grain corners at the vertices by arcs of radius r_c = Gamma/(T_L - T) "
        "(T_L: liquidus of the nominal composition), each at most half of either face; the "
        "solid they remove leaves the solid fraction (cooling models only; docs/theory.md).");
    prm.declare_entry("High-angle boundary energy",
                      "0.324",
                      Double(0),
                      "gamma_gb of high-angle grain boundaries in J/m^2 (Al: 0.324); boundaries with "
                      "gamma_gb < 2 gamma_sl bridge as soon as their film closes.");
    prm.declare_entry("Cut-off angle",
                      "15",
                      Double(0, 30),
                      "Read-Shockley cut-off misorientation in degrees, in (0, 30].");
    prm.declare_entry("Boundary thickness",
                      "5e-9",
                      Double(0),
                      "delta in m in the coalescence undercooling (gamma_gb - 2 gamma_sl)/(Delta S_f delta).");
    prm.declare_entry("Grid cells",
                      "20",
                      Integer(2),
                      "Finite volumes of each triangle's solid (back-diffusion), >= 2.");
    prm.leave_subsection();

    prm.enter_subsection("Material");
    prm.declare_entry("Viscosity", "1.5e-3", Double(0), "Liquid viscosity mu in Pa s (> 0; Al-Cu: 1.5e-3).");
    prm.declare_entry("Coalescence distance",
                      "5e-9",
                      Double(0),
                      "Interaction distance d in m: a film whose half-width reaches d/2 closes into a solid "
                      "bridge and its two grains move as one cluster.");
    prm.declare_entry(
        "Pipe radius",
        "0",
        dealii::Patterns::Anything(),
        "Radius r_p in m (>= 0) of the 3-D pipe at each channel end, one per D_av of depth "
        "(0: films only); or auto: each channel's r_p is the mean corner radius r_c at its "
        "two vertices (needs Solidification/Corner rounding = true).");
    prm.declare_entry("Impregnation factor",
                      "1.0",
                      Double(0),
                      "I = gamma_gs - gamma_sl in J/m^2; a film cavitates below p_c = p_gas - I/h.");
    prm.declare_entry("Pore gas pressure",
                      "0",
                      Double(),
                      "Pressure p_gas of the gas in a pore in Pa (0: vacuum, or a negligible hydrogen "
                      "partial pressure); the cavitation pressure of a film of half-width h is p_gas - I/h.");
    prm.declare_entry("Minimum overlap",
                      "1e-3",
                      Double(0, 1),
                      "Overlap, as a fraction of the face length, below which two faces no longer face "
                      "each other (no normal or shear resistance; the ends stay connected).");
    prm.declare_entry("Flux frame",
                      "junctions",
                      Selection("junctions|reference"),
                      "junctions: the fluxes a film draws from its vertices are taken relative to the "
                      "vertex regions, which move with their grains (every side of a region counted: "
                      "bridges, the RVE's sides, open mouths); a uniform velocity added to every grain "
                      "changes nothing. reference: the source paper's element alone (its eqs. 23-24, "
                      "drag on absolute tangential velocities), to reproduce the paper.");
    prm.leave_subsection();

    prm.enter_subsection("Load");
    prm.declare_entry("Case",
                      "none",
                      Selection("none|solidify|tension|permeability|macro"),
                      "none: microstructure only (cooled to the solid fraction unless the model is uniform); "
                      "solidify: the same, writing the solidification path; tension: the tension test (left and "
                      "bottom symmetry planes, right side pulled, top loaded by the pressure); "
                      "permeability: grains fixed, a pressure drop across the RVE; macro: a periodic RVE "
                      "under the macroscopic strain rate tensor and liquid pressure (FE2), to the final "
                      "strain |D|_F t.");
    prm.declare_entry("Strain rate", "4e-3", Double(0), "Imposed strain rate eps_dot in 1/s (> 0).");
    prm.declare_entry("Final strain",
                      "0.04",
                      Double(0),
                      "Engineering strain at which tension ends (> 0); macro: the run ends when |D|_F t "
                      "reaches it.");
    prm.declare_entry("Strain rate tensor",
                      "4e-3, -4e-3, 0",
                      Anything(),
                      "Macro: the macroscopic strain rate D_xx, D_yy, D_xy in 1/s (tensor components; "
                      "the RVE takes the symmetric part, no spin; undrained only the deviatoric part).");
    prm.declare_entry("Macro strain increment",
                      "1e-3",
                      Double(0),
                      "Macro: |D|_F times the length of one macroscopic step (one advance of the RVE, one "
                      "row of history.csv), > 0.");
    prm.declare_entry("Supply",
                      "liquid-area",
                      Selection("liquid-area|per-vertex"),
                      "Macro, drained: how the liquid drawn from the macro scale (tr(D) A) enters the "
                      "vertices: in proportion to their liquid area (docs/theory.md section 11) or the "
                      "same at every vertex (the alternative compared there).");
    prm.declare_entry("Initial state",
                      "",
                      Anything(),
                      "Macro: an RVE state file written by an earlier run (Output/State file) to "
                      "continue from; empty: a new RVE. It must come from the same Microstructure, "
                      "Solidification and Material entries.");
    prm.declare_entry(
        "Feeding",
        "ideal",
        Selection("ideal|none|both"),
        "ideal: liquid at the top held at the pressure, flux free; none: no flux at the top; "
        "both: ideal, then none on the same RVE (one stress-strain chart; the second run's "
        "files and summary keys end in _no_feeding). Macro: ideal = drained (liquid exchanged "
        "with the macro scale at the pressure), none = undrained (no exchange, the deviatoric part "
        "of D, the pressure is the mean total pressure).");
    prm.declare_entry("Pressure",
                      "0",
                      Double(),
                      "Pressure P_0 in Pa on the top side: a force -P_0 L_b n on its grains and, with "
                      "ideal feeding, the liquid pressure there. Macro: the macroscopic liquid pressure P "
                      "(drained: the RVE's mean liquid pressure; undrained: -tr(sigma)/2).");
    prm.declare_entry("Cavitation",
                      "false",
                      Bool(),
                      "Tension: pore nucleation (spec section 6). After each step the liquid channel "
                      "whose mean pressure is furthest below its cavitation pressure p_gas - I/h "
                      "(Material/Impregnation factor, Material/Pore gas pressure) becomes a pore, "
                      "until none is below: a pore carries no liquid, its vertices and faces stay at "
                      "the pressure it nucleated at. Off (the source paper's tension tests): pressures "
                      "may fall without bound; history.csv still counts the channels below p_c.");
    prm.declare_entry("Direction",
                      "both",
                      Selection("x|y|both"),
                      "Permeability: pressure drop along x, y or both (both gives the full tensor).");
    prm.declare_entry("Pressure drop",
                      "1",
                      Double(0),
                      "Permeability: pressure difference across the RVE in Pa (> 0; the response is linear).");
    prm.leave_subsection();

    prm.enter_subsection("Time stepping");
    prm.declare_entry("Scheme",
                      "heun",
                      Selection("euler|heun"),
                      "euler: forward Euler, one solve per step; heun: Heun's second-order rule, two.");
    prm.declare_entry("Step control",
                      "closure",
                      Selection("fixed|closure|adaptive"),
                      "fixed: constant strain increment; closure: no film closes by more than the "
                      "closure fraction per step; adaptive: error control (needs heun).");
    prm.declare_entry("Maximum strain increment", "1e-3", Double(0), "Largest strain increment per step (> 0).");
    prm.declare_entry("Closure fraction",
                      "0.3",
                      Double(0, 1),
                      "Largest relative closure of a film per step, in (0, 1).");
    prm.declare_entry("Tolerance",
                      "1e-2",
                      Double(0),
                      "Adaptive control: relative local error of the film half-widths per step.");
    prm.declare_entry("Maximum steps", "1000000", Integer(1), "The run stops after this many steps.");
    prm.declare_entry("Progress interval",
                      "100",
                      Integer(0),
                      "Print a progress line every this many steps (0: none).");
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    prm.declare_entry("Backend",
                      "automatic",
                      Selection("automatic|mumps|klu|umfpack"),
                      "Sparse direct solver; automatic picks KLU for small and MUMPS for large systems.");
    prm.declare_entry("Form",
                      "symmetric",
                      Selection("symmetric|unsymmetric"),
                      "symmetric: mass rows negated, symmetric indefinite (MUMPS LDL^T); unsymmetric: as "
                      "assembled (LU).");
    prm.declare_entry("Constraints",
                      "elimination",
                      Selection("elimination|penalty"),
                      "How imposed velocities and pressures enter: eliminated, or by a penalty term.");
    prm.declare_entry("Penalty factor",
                      "1e14",
                      Double(1),
                      "Penalty, relative to the row's diagonal (penalty constraints).");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry(
        "Pictures",
        "true",
        Bool(),
        "Write rve.svg (and rve.png when rsvg-convert is installed) and rve.vtu; "
        "tension runs also plot stress_strain.svg and cavitation_pressure.svg, cooled RVEs "
        "clusters_solid_fraction.svg (and permeability_solid_fraction.svg with Record "
        "permeability), each with a .png.");
    prm.declare_entry("Label grains", "false", Bool(), "Number the grains in rve.svg.");
    prm.declare_entry(
        "Save every",
        "0",
        Integer(0),
        "Tension: save pictures of every N-th accepted step, and always of the first and "
        "the last (0: none). SVG and VTU files are cheap; each PNG takes rsvg-convert a "
        "fraction of a second for 200 grains.");
    prm.declare_entry(
        "Step pictures",
        "svg, png, vtu",
        dealii::Patterns::MultipleSelection("svg|png|vtu"),
        "What each saved step writes: svg (steps/step_NNNNNN.svg: clusters, velocities, "
        "liquid flow, forces, pores), png (the same, when rsvg-convert is installed), vtu "
        "(steps/grains_NNNNNN.vtu and steps/channels_NNNNNN.vtu, listed in steps.pvd for "
        "ParaView); a comma-separated list.");
    prm.declare_entry("State file",
                      "rve-state.bin",
                      Anything(),
                      "Load/Case = macro: the RVE's whole state at the end, a versioned binary file "
                      "with a checksum, in the output directory (Load/Initial state continues from "
                      "it); empty: none.");
    prm.declare_entry("Initial grains",
                      "false",
                      Bool(),
                      "Step pictures: also draw every grain's initial solid outline, dashed (the "
                      "initial RVE outline is always drawn dashed).");
    prm.leave_subsection();

    declare_sweep_parameters(prm);
  }

  RveScene
  parse_rve_scene(dealii::ParameterHandler &prm, const std::string &scene)
  {
    const auto fail = [&](const std::string &message)
    { throw SceneError("Scene '" + scene + "': " + message); };
    RveScene result;
    result.output_directory = prm.get("Output directory");
    if (result.output_directory.empty())
      fail("Output directory is empty; name a directory.");

    prm.enter_subsection("Microstructure");
    result.random_nuclei.n_grains            = prm.get_integer("Number of grains");
    result.random_nuclei.mean_grain_diameter = prm.get_double("Mean grain diameter");
    result.random_nuclei.minimum_separation  = prm.get_double("Minimum separation");
    result.random_nuclei.seed                = prm.get_integer("Seed");
    result.nuclei_file                       = prm.get("Nuclei file");
    result.box.width                         = prm.get_double("Box width");
    result.box.height                        = prm.get_double("Box height");
    result.boundary = prm.get("Boundary") == "periodic" ? micro::BoundaryKind::periodic
                                                        : micro::BoundaryKind::box;
    result.tessellation.edge_tolerance = prm.get_double("Edge tolerance");
    prm.leave_subsection();

    prm.enter_subsection("Solidification");
    result.model          = prm.get("Model");
    result.solid_fraction = prm.get_double("Solid fraction");
    {
      micro::RveSolidificationParameters &p = result.solidification;
      p.model = result.model == "scheil" ? micro::SolidificationModel::scheil :
                result.model == "lever"  ? micro::SolidificationModel::lever :
                                           micro::SolidificationModel::back_diffusion;
      micro::AlloyParameters &a        = p.alloy;
      a.partition_coefficient          = prm.get_double("Partition coefficient");
      a.liquidus_slope                 = prm.get_double("Liquidus slope");
      a.nominal_composition            = prm.get_double("Nominal composition");
      a.melting_temperature            = prm.get_double("Melting temperature");
      a.eutectic_temperature           = prm.get_double("Eutectic temperature");
      a.solid_diffusivity              = prm.get_double("Solid diffusivity");
      a.solid_liquid_energy            = prm.get_double("Solid-liquid energy");
      a.entropy_of_fusion              = prm.get_double("Entropy of fusion");
      a.shrinkage                      = prm.get_double("Shrinkage");
      a.gibbs_thomson_coefficient       = prm.get_double("Gibbs-Thomson coefficient");
      p.corners.enabled                 = prm.get_bool("Corner rounding");
      p.coalescence.high_angle_energy  = prm.get_double("High-angle boundary energy");
      p.coalescence.cutoff_angle       = prm.get_double("Cut-off angle") * M_PI / 180;
      p.coalescence.boundary_thickness = prm.get_double("Boundary thickness");
      p.coalescence.solid_liquid_energy = a.solid_liquid_energy;
      p.coalescence.entropy_of_fusion   = a.entropy_of_fusion;
      p.grid.n_cells                    = prm.get_integer("Grid cells");
      result.cooling.cooling_rate          = prm.get_double("Cooling rate");
      result.cooling.temperature_step      = prm.get_double("Temperature step");
      result.cooling.target_solid_fraction = result.solid_fraction;
      result.record_permeability           = prm.get_bool("Record permeability");
      result.solidify_during_load          = prm.get_bool("Solidify during load");
    }
    prm.leave_subsection();

    prm.enter_subsection("Material");
    micro::MechanicsParameters &m = result.mechanics;
    m.material.viscosity          = prm.get_double("Viscosity");
    m.coalescence_distance        = prm.get_double("Coalescence distance");
    {
      const std::string pipe = prm.get("Pipe radius");
      if (pipe == "auto")
        result.solidification.corners.pipe_radius_from_corners = true;
      else
      {
        std::size_t used = 0;
        double radius    = -1;
        try
        {
          radius = std::stod(pipe, &used);
        }
        catch (const std::exception &)
        {
          used = 0;
        }
        if (used == 0 || pipe.find_first_not_of(" \t", used) != std::string::npos ||
            !(radius >= 0) || !std::isfinite(radius))
          fail(
              "Material/Pipe radius = " + pipe +
              ": give a radius in m (>= 0, e.g. 0 for films only) or auto (the corner radius, with "
              "Solidification/Corner rounding = true).");
        m.material.pipe_radius = radius;
      }
    }
    m.impregnation_factor         = prm.get_double("Impregnation factor");
    m.pore_gas_pressure           = prm.get_double("Pore gas pressure");
    m.material.minimum_overlap    = prm.get_double("Minimum overlap");
    m.flux_frame = prm.get("Flux frame") == "reference" ? micro::FluxFrame::reference : micro::FluxFrame::junctions;
    m.material.mean_grain_diameter = result.random_nuclei.mean_grain_diameter;
    result.solidification.coalescence.coalescence_distance = m.coalescence_distance;
    prm.leave_subsection();

    prm.enter_subsection("Load");
    result.load_case                  = prm.get("Case");
    result.tension.strain_rate        = prm.get_double("Strain rate");
    result.tension.final_strain       = prm.get_double("Final strain");
    result.tension.ideal_feeding      = prm.get("Feeding") != "none";
    result.feeding_both               = prm.get("Feeding") == "both";
    result.tension.pressure           = prm.get_double("Pressure");
    result.tension.cavitation         = prm.get_bool("Cavitation");
    // The coalescence rule under load: the same boundaries as the cooling's.
    result.tension.coalescence        = result.solidification.coalescence;
    result.macro.strain_increment     = prm.get_double("Macro strain increment");
    result.macro.supply               = prm.get("Supply");
    result.macro.initial_state        = prm.get("Initial state");
    const std::string tensor          = prm.get("Strain rate tensor");
    const std::string direction       = prm.get("Direction");
    result.permeability_directions    = { { direction != "y", direction != "x" } };
    result.permeability_pressure_drop = prm.get_double("Pressure drop");
    prm.leave_subsection();

    prm.enter_subsection("Time stepping");
    result.steps.scheme =
      prm.get("Scheme") == "heun" ? micro::TimeScheme::heun : micro::TimeScheme::forward_euler;
    const std::string control  = prm.get("Step control");
    result.steps.control       = control == "fixed"   ? micro::StepControl::fixed :
                                 control == "closure" ? micro::StepControl::closure :
                                                        micro::StepControl::adaptive;
    result.steps.max_strain_increment = prm.get_double("Maximum strain increment");
    result.steps.closure_fraction     = prm.get_double("Closure fraction");
    result.steps.tolerance            = prm.get_double("Tolerance");
    result.steps.max_steps            = prm.get_integer("Maximum steps");
    result.progress_interval          = prm.get_integer("Progress interval");
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    const std::string backend = prm.get("Backend");
    m.solver.backend          = backend == "mumps"   ? micro::SolverBackend::mumps :
                                backend == "klu"     ? micro::SolverBackend::klu :
                                backend == "umfpack" ? micro::SolverBackend::umfpack :
                                                       micro::SolverBackend::automatic;
    m.solver.symmetry         = prm.get("Form") == "symmetric" ? micro::MatrixSymmetry::symmetric_indefinite :
                                                                 micro::MatrixSymmetry::unsymmetric;
    m.constraints             = prm.get("Constraints") == "penalty" ? micro::ConstraintMethod::penalty :
                                                                      micro::ConstraintMethod::elimination;
    m.penalty_factor          = prm.get_double("Penalty factor");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    result.pictures     = prm.get_bool("Pictures");
    result.label_grains = prm.get_bool("Label grains");
    result.save_every     = prm.get_integer("Save every");
    result.initial_grains = prm.get_bool("Initial grains");
    result.macro.state_file = prm.get("State file");
    {
      const std::string formats = prm.get("Step pictures");
      for (const auto &[name, flag] : { std::pair<const char *, bool *>{ "svg", &result.step_svg },
                                        { "png", &result.step_png },
                                        { "vtu", &result.step_vtu } })
        *flag = formats.find(name) != std::string::npos;
    }
    prm.leave_subsection();

    // Checks that a pattern cannot express, each naming its entries.
    if (!(result.random_nuclei.mean_grain_diameter > 0))
      fail("Microstructure/Mean grain diameter = " +
           format_number(result.random_nuclei.mean_grain_diameter) +
           ": it must be a positive length (m).");
    if (result.random_nuclei.minimum_separation >= 1)
      fail("Microstructure/Minimum separation = " +
           format_number(result.random_nuclei.minimum_separation) + ": it must lie in [0, 1).");
    if (!(result.solid_fraction > 0 && result.solid_fraction < 1))
      fail("Solidification/Solid fraction = " + format_number(result.solid_fraction) +
           ": it must lie in (0, 1).");
    if (!result.nuclei_file.empty() && !(result.box.width > 0 && result.box.height > 0))
      fail("Microstructure/Nuclei file = " + result.nuclei_file +
           " needs Microstructure/Box width and Microstructure/Box height (> 0, m); they are " +
           format_number(result.box.width) + " and " + format_number(result.box.height) + ".");
    if (result.nuclei_file.empty() && (result.box.width > 0 || result.box.height > 0))
      fail("Microstructure/Box width and Box height are set but Microstructure/Nuclei file is "
           "not: random nuclei take their box from Number of grains and Mean grain diameter.");
    const auto positive = [&](const std::string &entry, const double value, const std::string &unit) {
      if (!(value > 0))
        fail(entry + " = " + format_number(value) + ": it must be positive (" + unit + ").");
    };
    positive("Material/Viscosity", m.material.viscosity, "Pa s");
    positive("Material/Coalescence distance", m.coalescence_distance, "m");
    if (result.load_case == "tension")
    {
      positive("Load/Strain rate", result.tension.strain_rate, "1/s");
      positive("Load/Final strain", result.tension.final_strain, "engineering strain");
      positive("Time stepping/Maximum strain increment", result.steps.max_strain_increment, "strain");
      if (!(result.steps.closure_fraction > 0 && result.steps.closure_fraction < 1))
        fail("Time stepping/Closure fraction = " + format_number(result.steps.closure_fraction) +
             ": it must lie in (0, 1).");
      if (result.steps.control == micro::StepControl::adaptive)
      {
        positive("Time stepping/Tolerance", result.steps.tolerance, "relative error");
        if (result.steps.scheme != micro::TimeScheme::heun)
          fail("Time stepping/Step control = adaptive estimates its error with Heun's scheme: set "
               "Time stepping/Scheme = heun.");
      }
      if (result.boundary != micro::BoundaryKind::box)
        fail("Load/Case = tension needs Microstructure/Boundary = box (its sides are the symmetry "
             "planes and the pulled side); periodic RVEs support Load/Case = permeability.");
    }
    if (result.load_case == "permeability")
      positive("Load/Pressure drop", result.permeability_pressure_drop, "Pa");
    if (result.load_case == "macro")
      check_macro_entries(result, tensor, fail);
    if (result.save_every > 0)
    {
      const std::string entry = "Output/Save every = " + std::to_string(result.save_every);
      if (result.load_case != "tension")
        fail(entry + " saves the steps of a tension test, but Load/Case = " + result.load_case +
             ": set Load/Case = tension or Output/Save every = 0.");
      if (!result.pictures)
        fail(entry +
             " asks for step pictures, but Output/Pictures = false: set Output/Pictures = true "
             "or Output/Save every = 0.");
      if (!result.step_svg && !result.step_png && !result.step_vtu)
        fail(entry + " needs at least one of svg, png, vtu in Output/Step pictures.");
    }
    if (result.model != "uniform")
    {
      if (!(result.cooling.cooling_rate < 0))
        fail("Solidification/Cooling rate = " + format_number(result.cooling.cooling_rate) +
             ": the RVE must cool (a negative rate, K/s).");
      positive("Solidification/Temperature step", result.cooling.temperature_step, "K");
      try
      {
        micro::check_alloy(result.solidification.alloy);
        micro::check_coalescence(result.solidification.coalescence);
      }
      catch (const micro::InputError &e)
      {
        const std::string what = e.what();
        fail(what.rfind("Solidification/", 0) == 0 || what.rfind("Material/", 0) == 0 ? what
                                                                                        : "Solidification/" + what);
      }
    }
    if (result.solidification.corners.enabled && result.model == "uniform")
      fail("Solidification/Corner rounding = true takes r_c from the undercooling below the "
           "liquidus, which needs a cooling model: set Solidification/Model to scheil, lever or "
           "back-diffusion.");
    if (result.solidification.corners.pipe_radius_from_corners &&
        !result.solidification.corners.enabled)
      fail("Material/Pipe radius = auto takes the pipe radius from the rounded corners: it needs "
           "Solidification/Corner rounding = true (or give Material/Pipe radius in m).");
    if (result.solidify_during_load && result.model == "uniform")
      fail("Solidification/Solidify during load = true needs a cooling model: set Solidification/Model to "
           "scheil, lever or back-diffusion.");
    if (result.model == "uniform" && result.load_case == "solidify")
      fail("Load/Case = solidify needs a cooling model: set Solidification/Model to scheil, lever or "
           "back-diffusion.");
    return result;
  }

  micro::Nuclei
  make_nuclei(const RveScene &scene)
  {
    if (scene.nuclei_file.empty())
      return micro::generate_random_nuclei(scene.random_nuclei);
    return micro::read_nuclei_csv(scene.nuclei_file, scene.box, scene.random_nuclei.seed);
  }
} // namespace hottear::coupling
