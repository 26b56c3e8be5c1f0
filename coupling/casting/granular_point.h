#pragma once

#include <micro/rve/granular_rve.h>
#include <micro/rve/micro_model.h>

#include <coupling/casting/dummy_rve.h>

#include <memory>

namespace hottear::coupling
{
  /**
   * The granular RVE of one coupled point (Coupling/RVE = granular,
   * docs/coupling.md "The granular RVE"). A point is called from its
   * creation on, but a granular RVE only exists in the mush: until the
   * point's g_s (the casting's path) at the start of a step reaches
   * Coupling/Window lower solid fraction it answers as liquid (no skeleton:
   * sigma' = 0, sigma = -P I, supply tr(D) A, Kozeny-Carman permeability, no
   * RVE step) and records its cooling history (when it crossed the
   * liquidus). At that first call in the window it builds its
   * micro::GranularRve: a solidifying scene is solidified from the liquidus
   * to the point's temperature at the point's mean cooling rate since its
   * liquidus crossing; a frozen (uniform) scene takes the point's g_s. From
   * then on each advance is the GranularRve's (Solidify during load follows
   * temperature_start -> temperature_end). A torn or locked RVE is not
   * advanced any more: its last output (and status) is held.
   *
   * save()/load() hold the wrapper's state and the GranularRve's own binary
   * state (none once it stopped: its held output is all that is left);
   * load() rebuilds the RVE from the recorded construction
   * (temperature, cooling rate, g_s) before reading it, so that a resumed
   * run continues bitwise.
   */
  class GranularPoint : public micro::MicroModel
  {
  public:
    /**
     * @p rve: the scene's RVE (seed already point-specific); @p liquid: the
     * dummy's settings for the liquid answer and the casting's g_s(T);
     * @p window_lower: g_s where the RVE is built; the point starts at
     * @p start_time (s) and @p temperature (K).
     */
    GranularPoint(const micro::GranularRveParameters &rve,
                  const DummyRve::Settings &liquid,
                  const double window_lower,
                  const double start_time,
                  const double temperature);
    ~GranularPoint() override;

    micro::MacroOutput
    advance(const micro::MacroInput &input, const double dt) override;

    void
    restore() override;

    void
    save(std::ostream &out) const override;

    void
    load(std::istream &in) override;

  private:
    /** What the point has seen and how its RVE was built (NaN: not yet). */
    struct State
    {
      double time = 0.;
      /** Liquidus crossing: time (s) and temperature (K) of the casting's path. */
      double liquidus_time        = -1.;
      double liquidus_temperature = 0.;
      bool built = false;
      /** The RVE's construction: temperature (K), cooling rate (K/s), g_s. */
      double build_temperature  = 0.;
      double build_cooling_rate = 0.;
      double build_solid_fraction = 0.;
      /** Torn or locked: the output is held. */
      bool stopped = false;
      micro::MacroOutput held;
    };

    micro::MacroOutput
    liquid(const micro::MacroInput &input) const;
    /** Makes the GranularRve from state's construction record. */
    void
    build();

    micro::GranularRveParameters parameters;
    DummyRve::Settings settings;
    double window_lower;
    /** Area of the RVE's periodic cell (m^2 per unit depth): the liquid's supply tr(D) A. */
    double area;
    State state, previous;
    std::unique_ptr<micro::GranularRve> rve;
    /** The last advance advanced the RVE (restore() restores it). */
    bool rve_advanced = false;
};
} // namespace hottear::coupling
