#pragma once

#include <memory>
#include <string>

namespace hottear::macro
{
  /**
   * A solidification path: the solid fraction g_s(T) of the alloy as a
   * function of temperature (K), with g_s = 0 above the liquidus and g_s = 1
   * at and below the solidus, non-increasing in T. docs/macro.md, eq. (2)-(4).
   *
   * This header is deal.II-free on purpose: the same path is the one the
   * granular RVE must see. micro's own path (`Solidification path = micro`)
   * is computed by coupling/ and comes in as a TabulatedPath
   * (tabulated_path.h).
   */
  class SolidificationPath
  {
  public:
    virtual ~SolidificationPath() = default;

    /** Solid fraction g_s(T), in [0, 1]. */
    virtual double
    solid_fraction(const double temperature) const = 0;

    /** dg_s/dT (1/K), <= 0; one-sided (from below) at kinks. */
    virtual double
    solid_fraction_derivative(const double temperature) const = 0;

    /** Liquidus temperature (K): g_s = 0 above. */
    double
    liquidus() const
    {
      return liquidus_temperature;
    }

    /**
     * Solidus temperature of the path (K): where its g_s reaches 1, g_s = 1
     * at and below (for the lever rule possibly above Material/Solidus
     * temperature, the eutectic).
     */
    double
    solidus() const
    {
      return solidus_temperature;
    }

  protected:
    SolidificationPath(const double liquidus, const double solidus)
        : liquidus_temperature(liquidus), solidus_temperature(solidus)
    {
    }

    const double liquidus_temperature;
    const double solidus_temperature;
  };

  /** g_s linear in T between liquidus and solidus (eq. 2). */
  class LinearPath : public SolidificationPath
  {
  public:
    LinearPath(const double liquidus, const double solidus);
    double
    solid_fraction(const double temperature) const override;
    double
    solid_fraction_derivative(const double temperature) const override;
  };

  /**
   * Scheil (no diffusion in the solid, eq. 3) or lever rule (complete
   * diffusion, eq. 4) for a binary alloy with a linear phase diagram: melting
   * temperature of the pure solvent T_m, partition coefficient k. The liquid
   * left at the solidus (the eutectic temperature) solidifies linearly over
   * the eutectic interval [T_s, T_s + dT_e], so that g_s stays continuous and
   * the enthalpy strictly increasing.
   */
  class BinaryAlloyPath : public SolidificationPath
  {
  public:
    enum class Rule
    {
      scheil,
      lever
    };

    /** Throws InputError if the data are inconsistent (see the .cc). */
    BinaryAlloyPath(const Rule rule,
                    const double liquidus,
                    const double solidus,
                    const double melting_temperature,
                    const double partition_coefficient,
                    const double eutectic_interval);
    double
    solid_fraction(const double temperature) const override;
    double
    solid_fraction_derivative(const double temperature) const override;

  private:
    /** The rule's own g_s(T) above the eutectic interval, possibly reaching 1. */
    double
    rule_fraction(const double temperature) const;
    double
    rule_derivative(const double temperature) const;

    const Rule rule;
    const double melting_temperature;
    const double partition_coefficient;
    const double eutectic_interval;
    /** Material/Solidus temperature: where the eutectic interval ends (K). */
    const double eutectic_temperature;
    /** g_s at the top of the eutectic interval. */
    double fraction_at_eutectic_start;
  };

  /**
   * Checks the phase-diagram entries shared by the scheil, lever and micro
   * paths: melting temperature of the pure solvent above the liquidus,
   * partition coefficient in (0, 1), eutectic interval in (0, liquidus -
   * solidus). Throws InputError naming the Material/ entries and @p name.
   */
  void
  check_binary_alloy(const std::string &name,
                     const double liquidus,
                     const double solidus,
                     const double melting_temperature,
                     const double partition_coefficient,
                     const double eutectic_interval);

  /**
   * Makes the path named by @p name ("linear", "scheil" or "lever"). "micro"
   * is refused with an InputError: macro may not call micro, so that path is
   * computed by coupling/ (coupling/solidification/micro_path.h) and passed to
   * ThermalModel as a TabulatedPath.
   */
  std::unique_ptr<SolidificationPath>
  make_solidification_path(const std::string &name,
                           const double liquidus,
                           const double solidus,
                           const double melting_temperature,
                           const double partition_coefficient,
                           const double eutectic_interval);
} // namespace hottear::macro
