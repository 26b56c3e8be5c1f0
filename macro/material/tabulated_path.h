#pragma once

#include <macro/material/solidification_path.h>

#include <string>
#include <utility>
#include <vector>

namespace hottear::macro
{
  /** One row of a solidification path table: temperature (K), solid fraction. */
  using PathPoint = std::pair<double, double>;

  /**
   * A solidification path given as a table of (T, g_s) points, g_s linear in T
   * between them (docs/macro.md, "Tabulated paths"): 0 above the table's
   * liquidus, 1 at and below its solidus. The table comes from outside macro
   * (micro's RVE solidification, computed by coupling/, or a measured path);
   * macro only interpolates it.
   *
   * The enthalpy relation e(T) = C T + Λ (1 - g_s(T)) evaluates g_s directly,
   * so the latent heat released between two temperatures is exactly
   * Λ (g_s(T_2) - g_s(T_1)) of this piecewise-linear g_s: no quadrature of
   * dg_s/dT is involved, and e(T) is continuous and strictly increasing.
   *
   * deal.II-free, like the other paths.
   */
  class TabulatedPath : public SolidificationPath
  {
  public:
    /**
     * @p points in cooling order (T strictly decreasing) or heating order (T
     * strictly increasing), g_s in [0, 1], not increasing as T rises, 0 at the
     * hottest and 1 at the coldest point. Throws InputError naming the first
     * offending row, counted from 0 in the order given, and @p origin (e.g.
     * "the micro path" or a file name).
     */
    TabulatedPath(std::vector<PathPoint> points, const std::string &origin);

    double
    solid_fraction(const double temperature) const override;

    /** Slope of the segment below @p temperature (1/K); 0 outside (solidus, liquidus). */
    double
    solid_fraction_derivative(const double temperature) const override;

    /** The table in cooling order (T decreasing), as used. */
    std::vector<PathPoint>
    points() const;

    /**
     * The path of an alloy whose liquid left at the eutectic temperature T_E
     * solidifies there at once: @p primary (cooling order, ending at or above
     * T_E) holds the primary solidification, after which g_s jumps to 1 at
     * T_E. A jump is an isothermal plateau of e(T) that the enthalpy
     * inversion cannot represent, so, as for the scheil and lever paths, the
     * rest of the liquid solidifies linearly over [T_E, T_E + @p
     * eutectic_interval]: the rows below T_E + interval are replaced by the
     * interpolated g_s there and (T_E, 1). If @p primary reaches g_s = 1
     * above that (complete back-diffusion), the table ends there and nothing
     * is replaced. Throws InputError if @p primary does not reach down to
     * T_E + interval while g_s < 1, or is not a valid table.
     */
    static TabulatedPath
    with_eutectic_release(const std::vector<PathPoint> &primary,
                          const double eutectic_temperature,
                          const double eutectic_interval,
                          const std::string &origin);

  private:
    /** A checked table: ascending temperatures and their solid fractions. */
    struct Columns
    {
      std::vector<double> temperatures;
      std::vector<double> fractions;
    };

    /** Checks @p points (see the constructor) and sorts them by rising T. */
    static Columns
    check_table(std::vector<PathPoint> points, const std::string &origin);

    explicit TabulatedPath(Columns columns);

    /** Ascending temperatures and their solid fractions (descending). */
    std::vector<double> temperatures;
    std::vector<double> fractions;
  };
} // namespace hottear::macro
