#include <macro/base/exceptions.h>
#include <macro/material/tabulated_path.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hottear::macro
{
  namespace
  {
    std::string
    row(const std::vector<PathPoint> &points, const std::size_t k)
    {
      std::ostringstream out;
      out.precision(10);
      out << "row " << k << " (T = " << points[k].first << " K, g_s = " << points[k].second << ")";
      return out.str();
    }

    /** Smallest index with g_s = 0 (the zeros are a suffix of the ascending table). */
    double
    liquidus_of(const std::vector<double> &temperatures, const std::vector<double> &fractions)
    {
      std::size_t i = fractions.size() - 1;
      while (i > 0 && fractions[i - 1] == 0.)
        --i;
      return temperatures[i];
    }

    /** Largest index with g_s = 1 (the ones are a prefix). */
    double
    solidus_of(const std::vector<double> &temperatures, const std::vector<double> &fractions)
    {
      std::size_t i = 0;
      while (i + 1 < fractions.size() && fractions[i + 1] == 1.)
        ++i;
      return temperatures[i];
    }
  } // namespace

  TabulatedPath::Columns
  TabulatedPath::check_table(std::vector<PathPoint> points, const std::string &origin)
  {
    const auto fail = [&](const std::string &what)
    { throw InputError("solidification path table of " + origin + ": " + what); };
    if (points.size() < 2)
      fail("it has " + std::to_string(points.size()) +
           " rows; a path needs at least 2 (liquidus with g_s = 0, solidus with g_s = 1)");
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const auto [t, g] = points[k];
      if (!std::isfinite(t) || !(t > 0.))
        fail(row(points, k) + ": temperatures must be finite and positive (K)");
      if (!std::isfinite(g) || g < 0. || g > 1.)
        fail(row(points, k) + ": the solid fraction must lie in [0, 1]");
    }
    const bool cooling = points[1].first < points[0].first;
    for (std::size_t k = 1; k < points.size(); ++k)
    {
      const double dt = points[k].first - points[k - 1].first;
      if (!(cooling ? dt < 0. : dt > 0.))
        fail(row(points, k) + " after " + row(points, k - 1) + ": temperatures must be strictly " +
             (cooling ? "decreasing" : "increasing") + " (the order of the first two rows)");
      const double dg = points[k].second - points[k - 1].second;
      if (cooling ? dg < 0. : dg > 0.)
        fail(row(points, k) + " after " + row(points, k - 1) +
             ": the table is not monotone; g_s must not decrease as the temperature falls");
    }
    if (!cooling)
      std::reverse(points.begin(), points.end());
    if (points.front().second != 0.)
      fail(row(points, 0) + " is the hottest row: it must be liquid (g_s = 0)");
    if (points.back().second != 1.)
      fail(row(points, points.size() - 1) + " is the coldest row: it must be solid (g_s = 1)");

    Columns columns;
    for (auto p = points.rbegin(); p != points.rend(); ++p)
    {
      columns.temperatures.push_back(p->first);
      columns.fractions.push_back(p->second);
    }
    return columns;
  }

  TabulatedPath::TabulatedPath(std::vector<PathPoint> points, const std::string &origin)
      : TabulatedPath(check_table(std::move(points), origin))
  {
  }

  TabulatedPath::TabulatedPath(Columns columns)
      : SolidificationPath(liquidus_of(columns.temperatures, columns.fractions),
                           solidus_of(columns.temperatures, columns.fractions)),
        temperatures(std::move(columns.temperatures)), fractions(std::move(columns.fractions))
  {
  }

  double
  TabulatedPath::solid_fraction(const double temperature) const
  {
    if (temperature >= liquidus_temperature)
      return 0.;
    if (temperature <= solidus_temperature)
      return 1.;
    // temperatures[i - 1] < T <= temperatures[i].
    const std::size_t i = std::lower_bound(temperatures.begin(), temperatures.end(), temperature) -
                          temperatures.begin();
    const double weight =
        (temperature - temperatures[i - 1]) / (temperatures[i] - temperatures[i - 1]);
    return fractions[i - 1] + weight * (fractions[i] - fractions[i - 1]);
  }

  double
  TabulatedPath::solid_fraction_derivative(const double temperature) const
  {
    if (temperature >= liquidus_temperature || temperature <= solidus_temperature)
      return 0.;
    const std::size_t i = std::lower_bound(temperatures.begin(), temperatures.end(), temperature) -
                          temperatures.begin();
    return (fractions[i] - fractions[i - 1]) / (temperatures[i] - temperatures[i - 1]);
  }

  std::vector<PathPoint>
  TabulatedPath::points() const
  {
    std::vector<PathPoint> out;
    for (std::size_t i = temperatures.size(); i-- > 0;)
      out.emplace_back(temperatures[i], fractions[i]);
    return out;
  }

  TabulatedPath
  TabulatedPath::with_eutectic_release(const std::vector<PathPoint> &primary,
                                       const double eutectic_temperature,
                                       const double eutectic_interval,
                                       const std::string &origin)
  {
    std::ostringstream where;
    where.precision(10);
    where << "T_E + interval = " << eutectic_temperature << " + " << eutectic_interval << " K";
    if (!(eutectic_interval > 0.))
      throw InputError("solidification path table of " + origin +
                       ": the eutectic interval must be positive (" + where.str() + ")");
    const double release_start = eutectic_temperature + eutectic_interval;
    std::vector<PathPoint> table;
    for (std::size_t k = 0; k < primary.size(); ++k)
    {
      const auto [t, g] = primary[k];
      if (t > release_start)
      {
        table.push_back(primary[k]);
        if (g >= 1.)
          return TabulatedPath(std::move(table), origin); // solid before the eutectic
        continue;
      }
      if (k == 0)
        break; // reported below: no primary solidification above the release
      // primary[k - 1] lies above the release, primary[k] at or below it.
      const auto [t0, g0] = primary[k - 1];
      const double g_start =
          t == release_start ? g : g0 + (release_start - t0) / (t - t0) * (g - g0);
      table.emplace_back(release_start, std::min(g_start, 1.));
      if (g_start < 1.)
        table.emplace_back(eutectic_temperature, 1.);
      return TabulatedPath(std::move(table), origin);
    }
    throw InputError(
        "solidification path table of " + origin +
        ": the primary solidification must reach down to " + where.str() +
        " (or to g_s = 1 above it) with rows on both sides; the last row is at " +
        (primary.empty() ? std::string("(no rows)") : row(primary, primary.size() - 1)));
  }
} // namespace hottear::macro
