#pragma once

#include <micro/mechanics/macro_load.h>
#include <micro/mechanics/step_parameters.h>
#include <micro/microstructure/nuclei.h>
#include <micro/rve/micro_model.h>
#include <micro/solidification/rve_solidification.h>

#include <memory>
#include <string>

namespace hottear::micro
{
  /** What a granular RVE is built from (its parameters and its seed). */
  struct GranularRveParameters
  {
    /** Grains, mean diameter, hard-core separation and the seed of the nuclei. */
    RandomNucleiParameters nuclei;
    /**
     * Solidify the fully liquid RVE from the liquidus to
     * initial_temperature at cooling_rate (true), or take a frozen
     * structure of uniform solid fraction solid_fraction (false).
     */
    bool solidify         = false;
    double solid_fraction = 0.92;
    RveSolidificationParameters solidification;
    /** Temperature the RVE is solidified to before its first advance, K. */
    double initial_temperature = 900;
    /**
     * > 0: solidify to this mean solid fraction instead (located to 1e-6;
     * the temperature reached is then the initial temperature).
     */
    double target_solid_fraction = 0;
    /** Cooling rate of the initial solidification, K/s (< 0). */
    double cooling_rate = -1;
    /** Temperature change per step of the initial solidification, K. */
    double temperature_step = 1;
    /** Keep solidifying during advance() from temperature_start to temperature_end. */
    bool solidify_during_load = false;
    MechanicsParameters mechanics;
    MacroFeeding feeding = MacroFeeding::drained;
    SupplyRule supply    = SupplyRule::liquid_area;
    /**
     * The micro steps: the stepping engine's scheme and step control (Heun,
     * closure bound 0.3 by default), max_strain_increment bounding |D|_F dt,
     * the balance tolerance, and tearing when a grain moves faster than
     * tear_velocity_ratio |D|_F L_V.
     */
    StepParameters steps;
    /**
     * Pore nucleation (the engine's, as in the tension test). Not supported
     * under a macroscopic load: the constructor refuses true (the pores'
     * gauge shift balances only the liquid vertices, so the first step
     * after a nucleation failed with a force imbalance of 3e-9..2e-8).
     */
    bool nucleate_pores = false;
    /** Without pore nucleation: a film below its cavitation pressure p_gas - I/h tears the RVE. */
    bool cavitation_tears = true;
    /**
     * Micro step records the engine keeps (0: all). The component needs
     * only the last; a coupled casting advances an RVE thousands of steps,
     * and every record kept is also in the state file.
     */
    std::size_t history_records = 1;
  };

  /**
   * A periodic granular RVE driven by a macroscopic strain rate and liquid
   * pressure: micro::MicroModel for the coupling (docs/theory.md section 11,
   * docs/user-guide.md "The RVE under a macroscopic load"). Built from its
   * parameters and seed: nuclei, periodic tessellation, solidification to
   * the initial temperature. Each advance() sub-steps the network on the
   * shared stepping engine (StepEngine with a MacroLoadCase: step control,
   * closure events, coalescence, locking, pores, solidification during
   * load) and returns the averages at the end; restore() goes back to before the last advance;
   * save()/load() write and read the whole state (one versioned binary
   * file with a checksum).
   */
  class GranularRve : public MicroModel
  {
  public:
    /** Throws InputError for bad parameters (naming them) and TessellationError. */
    explicit GranularRve(const GranularRveParameters &parameters);
    ~GranularRve() override;
    GranularRve(const GranularRve &) = delete;
    GranularRve &
    operator=(const GranularRve &) = delete;

    MacroOutput
    advance(const MacroInput &input, double dt) override;

    void
    restore() override;

    void
    save(std::ostream &out) const override;

    /** As MicroModel::load(); errors name @p file_name. */
    void
    load(std::istream &in, const std::string &file_name);

    void
    load(std::istream &in) override
    {
      load(in, "the RVE state");
    }

    /** The current mechanical state (displacements, G, bridges). */
    const NetworkState &
    state() const;
    const Topology &
    topology() const;
    /** The solid fractions in use. */
    const SolidState &
    solid_state() const;
    /** Temperature of a solidifying RVE, K (NaN for a frozen structure). */
    double
    temperature() const;
    /** Time advanced so far, s. */
    double
    time() const;
    /** Micro steps taken so far. */
    unsigned
    n_steps() const;
    /** The stepping engine's solves so far (trials, events, corrector solves). */
    unsigned
    n_solves() const;

    /** Format version of save(); load() refuses others. */
    static constexpr std::uint32_t format_version = 1;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace hottear::micro
