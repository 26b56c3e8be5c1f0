#pragma once

#include <micro/mechanics/load_cases.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <cstdint>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace hottear::coupling
{
  /**
   * Everything an RVE scene asks for, in micro's plain structs. Filled from
   * a ParameterHandler by parse_rve_scene(); micro never sees deal.II.
   */
  struct RveScene
  {
    std::string output_directory;

    // subsection Microstructure
    micro::BoundaryKind boundary = micro::BoundaryKind::box;
    micro::RandomNucleiParameters random_nuclei;
    /** CSV of nucleus positions (m); empty: random nuclei. */
    std::string nuclei_file;
    /** Box of a nuclei file (m). */
    micro::Box box;
    micro::TessellationOptions tessellation;

    // subsection Solidification
    /** uniform, scheil, lever or back-diffusion. */
    std::string model     = "back-diffusion";
    /** uniform: every triangle's g; the others: the target the RVE cools to. */
    double solid_fraction = 0.92;
    micro::RveSolidificationParameters solidification;
    micro::CoolingParameters cooling;
    /** Compute K_xx, K_yy at every recorded step of the cooling. */
    bool record_permeability = false;
    /** Keep cooling during the load case (tension) instead of freezing the structure. */
    bool solidify_during_load = false;

    // subsection Material, Solver (the mechanics)
    micro::MechanicsParameters mechanics;

    // subsection Load
    /** none (microstructure only), solidify, tension, permeability or macro. */
    std::string load_case = "none";
    micro::TensionParameters tension;
    /** Load/Feeding = both: run ideal feeding (tension.ideal_feeding), then no feeding. */
    bool feeding_both = false;
    /** Permeability directions: X, Y. */
    std::array<bool, 2> permeability_directions = { { true, true } };
    /** Pressure difference across the RVE for the permeability, Pa. */
    double permeability_pressure_drop = 1;

    /** Load/Case = macro: the periodic RVE under a macroscopic strain rate (docs/user-guide.md). */
    struct Macro
    {
      /** D_xx, D_yy, D_xy (tensor components), 1/s. */
      std::array<double, 3> strain_rate{ { 4e-3, -4e-3, 0 } };
      /** |D|_F t of one advance (one macroscopic step). */
      double strain_increment = 1e-3;
      /** liquid-area or per-vertex. */
      std::string supply = "liquid-area";
      /** State file to start from (written by an earlier run); empty: a new RVE. */
      std::string initial_state;
      /** State file written at the end (in the output directory); empty: none. */
      std::string state_file = "rve-state.bin";
    } macro;

    // subsection Time stepping
    micro::StepParameters steps;
    /** Print a progress line every this many steps (0: none). */
    unsigned progress_interval = 100;

    // subsection Output
    bool pictures     = true;
    bool label_grains = false;
    /** Tension: save every this many accepted steps, and the first and last (0: none). */
    unsigned save_every = 0;
    /** What a saved step writes. */
    bool step_svg = true, step_png = true, step_vtu = true;
    /** Step pictures: draw the initial solid outlines, dashed. */
    bool initial_grains = false;
  };

  /** Declares every RVE scene entry with default, pattern and documentation (units). */
  void
  declare_rve_parameters(dealii::ParameterHandler &prm);

  /**
   * Reads the declared entries and checks those that depend on each other.
   * @p scene names the scene in messages. Throws SceneError naming the
   * entries involved.
   */
  RveScene
  parse_rve_scene(dealii::ParameterHandler &prm, const std::string &scene);

  /** The nuclei the scene asks for (random from the seed, or read from the nuclei file). */
  micro::Nuclei
  make_nuclei(const RveScene &scene);
} // namespace hottear::coupling
