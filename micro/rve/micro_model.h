#pragma once

#include <array>
#include <iosfwd>
#include <string>

namespace hottear::micro
{
  /**
   * The RVE contract (../shared/spec/architecture.md, "The RVE contract"),
   * shaped like preCICE Micro Manager's micro simulation: what a macroscopic
   * point hands its RVE for one macro step, and what it gets back. Plain
   * values in SI units, tension positive, 2-D tensors in Voigt order
   * (xx, yy, xy). The granular RVE (micro/) and the coupling's analytic
   * dummy RVE both implement MicroModel; coupling/ never sees more of micro
   * than this header for the exchange itself.
   *
   * Additive changes only (new fields with defaults): coupling/ and micro/
   * are built against it in parallel.
   */
  struct MacroInput
  {
    /**
     * Symmetric macroscopic strain-rate tensor D = (D_xx, D_yy, D_xy),
     * constant over the step, 1/s. D_xy is the tensor component (not the
     * engineering shear rate 2 D_xy).
     */
    std::array<double, 3> strain_rate{{0., 0., 0.}};
    /** Macroscopic liquid pressure P, the RVE's mean liquid pressure, Pa. */
    double liquid_pressure = 0.;
    /** Temperature at the start and at the end of the step, K. */
    double temperature_start = 0.;
    double temperature_end   = 0.;
  };

  /** How an advance ended: physical outcomes are not exceptions. */
  enum class MicroStatus
  {
    /** Advanced over the whole step. */
    ok,
    /** The grains jammed: the film network carries the load without a liquid path (bridged clusters span the RVE). */
    locked,
    /** Pores cut the RVE: a hot tear at this point (physical, reported, not a failure). */
    torn,
    /** The RVE could not advance (singular system, step underflow, unbalanced rows); MacroOutput::reason says why. */
    failed
  };

  /** The word written to points.csv / summary.json for a status. */
  inline const char *
  to_string(const MicroStatus s)
  {
    switch (s)
      {
        case MicroStatus::ok:
          return "ok";
        case MicroStatus::locked:
          return "locked";
        case MicroStatus::torn:
          return "torn";
        case MicroStatus::failed:
          return "failed";
      }
    return "failed";
  }

  /** What an RVE returns at the end of a step. */
  struct MacroOutput
  {
    MicroStatus status = MicroStatus::ok;
    /** Why the status is not ok (which grain/vertex/step), empty when ok. */
    std::string reason;
    /** Total stress sigma (xx, yy, xy), Pa. */
    std::array<double, 3> stress{{0., 0., 0.}};
    /** Terzaghi effective stress sigma' = sigma + P I (xx, yy, xy), Pa. */
    std::array<double, 3> effective_stress{{0., 0., 0.}};
    /**
     * Tangent d sigma' / d [D_xx, D_yy, 2 D_xy] at the step's end geometry,
     * rows and columns in Voigt order, Pa s. sigma' = T e + shrinkage_stress
     * (sigma' = T e only without solidification during the load).
     */
    std::array<std::array<double, 3>, 3> tangent{};
    /** Permeability tensor (K_xx, K_yy, K_xy) at the step's end geometry, m^2. */
    std::array<double, 3> permeability{{0., 0., 0.}};
    /**
     * Liquid the RVE draws from the macro scale per unit depth (its demand on
     * the macroscopic Darcy flow; tr(D) times its area for rigid grains), m^2/s.
     */
    double liquid_supply = 0.;
    /** min over liquid films of (p - p_c): negative means cavitating, Pa. */
    double cavitation_margin = 0.;
    /** Pore area over RVE area. */
    double pore_fraction = 0.;
    /** Solid fraction at the step's end. */
    double solid_fraction = 0.;
    /**
     * Micro dissipation per unit area, W/m^2. Hill–Mandel: sigma' : D plus
     * shrinkage_power (zero unless the RVE solidifies during the load).
     */
    double dissipation = 0.;
    /**
     * The stress sigma'_0 (xx, yy, xy) of the solidification shrinkage flow
     * alone (D = 0 at the step's end geometry), Pa: the response is affine,
     * effective_stress = tangent [D_xx, D_yy, 2 D_xy] + shrinkage_stress.
     * Zero for a frozen RVE.
     */
    std::array<double, 3> shrinkage_stress{{0., 0., 0.}};
    /** dissipation - sigma' : D, W/m^2: the shrinkage flow's share (zero for a frozen RVE). */
    double shrinkage_power = 0.;
    /** Micro steps taken in this advance. */
    unsigned int n_steps = 0;
  };

  /**
   * One RVE as the coupling drives it. Constructed from its parameters and
   * a seed by the implementation; then advanced one macro step at a time.
   */
  class MicroModel
  {
  public:
    virtual ~MicroModel() = default;

    /**
     * Advances over @p dt (s, > 0) under @p input; sub-steps with its own
     * step control. Physical outcomes (locked, torn) and failures to advance
     * come back in MacroOutput::status; only programming errors throw.
     */
    virtual MacroOutput
    advance(const MacroInput &input, double dt) = 0;

    /** Back to the state before the last advance (a rejected macro step). */
    virtual void
    restore() = 0;

    /** Writes the whole state (a checkpoint); load() of it continues bitwise. */
    virtual void
    save(std::ostream &out) const = 0;

    /** Reads a state written by save(); throws with what is wrong (truncated, corrupt, incompatible). */
    virtual void
    load(std::istream &in) = 0;
  };
} // namespace hottear::micro
