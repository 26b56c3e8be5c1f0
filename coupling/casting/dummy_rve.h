#pragma once

#include <micro/rve/micro_model.h>

#include <functional>
#include <string>

namespace hottear::coupling
{
  /**
   * The analytic RVE of the coupling's tests and examples (docs/coupling.md,
   * "The dummy RVE"): it honours micro::MicroModel like the granular RVE, and
   * its response is the macro model's own mushy-zone laws, so that a two-way
   * run with it reproduces the uncoupled run:
   *  - effective stress sigma' = V [D_xx, D_yy, 2 D_xy] with the Newtonian
   *    viscosity matrix of Mechanics/Mush (shear eta, bulk zeta) times
   *    Viscosity factor times (|D| / D_0)^(m - 1) (m = Rate exponent; a
   *    secant tangent); total stress sigma = sigma' - P I;
   *  - permeability: Kozeny-Carman of Feeding at g_s(T_end);
   *  - cavitation margin P - p_c, liquid supply tr(D) a^2;
   *  - pore fraction: while the margin is <= 0 (cavitating or cut off), the
   *    unfed dilatation max(0, tr D) dt plus the shrinkage beta dg_s become
   *    pores; torn at Tear pore fraction (and stays torn).
   * Its state (time, temperature, g_s, accumulated strain, pore fraction,
   * step counter, torn flag, and the same before the last advance) is saved
   * and loaded bitwise.
   */
  class DummyRve : public micro::MicroModel
  {
  public:
    /** Everything the dummy's response depends on (SI units). */
    struct Settings
    {
      double shear_viscosity = 1e3;
      double bulk_viscosity  = 1e3;
      double viscosity_factor = 1.;
      double rate_exponent    = 1.;
      double reference_rate   = 1e-3;
      double permeability_length    = 50e-6;
      double kozeny_carman_constant = 180.;
      double cavitation_pressure    = 0.98e5;
      double shrinkage              = 0.07;
      double tear_pore_fraction     = 0.01;
      double size                   = 1e-3;
      /** g_s(T): the casting's solidification path. */
      std::function<double(double)> solid_fraction;
      /** Injected failure (tests): the advances covering this time (s) fail; none if < 0. */
      double failure_time = -1.;
      /** How many covering advances fail (a large number: persistent). */
      unsigned int failure_count = 0;
    };

    /** An RVE at time @p start_time (s) and temperature @p temperature (K). */
    DummyRve(const Settings &settings,
             const unsigned int seed,
             const double start_time,
             const double temperature);

    micro::MacroOutput
    advance(const micro::MacroInput &input, const double dt) override;

    void
    restore() override;

    void
    save(std::ostream &out) const override;

    void
    load(std::istream &in) override;

    /** The viscosity matrix (Pa s, Voigt with engineering shear) for strain rate @p d. */
    std::array<std::array<double, 3>, 3>
    viscosity(const std::array<double, 3> &d) const;

  private:
    struct State
    {
      double time        = 0.;
      double temperature = 0.;
      double solid_fraction = 0.;
      std::array<double, 3> strain{ { 0., 0., 0. } };
      double pore_fraction = 0.;
      unsigned long n_steps = 0;
      bool torn = false;
    };

    Settings settings;
    unsigned int seed;
    State state, previous;
    /**
     * Injected failures still to come. Not part of the state: restore() and
     * load() (the coupling's retries and cuts) must not re-arm a failure that
     * was consumed, and the covering time is met only once in a run.
     */
    unsigned int failures_left = 0;
  };
} // namespace hottear::coupling
