#include <macro/base/exceptions.h>
#include <macro/thermal/solid_fraction_history.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hottear::macro
{
  double
  SolidFractionHistory::temperature_at(const SolidificationPath &path, const double fraction)
  {
    if (!(fraction > 0. && fraction <= 1.))
      throw SolverError("solid-fraction history: fraction " + std::to_string(fraction) +
                        " is not in (0, 1]");
    // g_s is non-increasing in T, 0 above the liquidus and 1 at the solidus.
    double hot  = path.liquidus() + 1.;
    double cold = path.solidus() - 1.;
    while (path.solid_fraction(cold) < fraction && cold > 0.)
      cold -= 10.;
    for (unsigned int it = 0; it < 200 && hot - cold > 1e-10; ++it)
    {
      const double middle = 0.5 * (hot + cold);
      (path.solid_fraction(middle) >= fraction ? cold : hot) = middle;
    }
    return cold;
  }

  std::vector<double>
  SolidFractionHistory::thresholds(const double fraction,
                                   const SolidificationPath &path,
                                   const std::vector<EnthalpyRelation> &relations,
                                   const std::vector<double> &metal_volume,
                                   const double reference_capacity)
  {
    const double temperature = temperature_at(path, fraction);
    std::vector<double> out(relations.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < relations.size(); ++k)
      if (metal_volume[k] > 0.)
        out[k] = relations[k].enthalpy(temperature) / reference_capacity;
    return out;
  }

  unsigned int
  SolidFractionHistory::add_fraction(const double fraction,
                                     const SolidificationPath &path,
                                     const std::vector<EnthalpyRelation> &relations,
                                     const std::vector<double> &metal_volume,
                                     const double reference_capacity)
  {
    fraction_thresholds.push_back(
        thresholds(fraction, path, relations, metal_volume, reference_capacity));
    return fraction_thresholds.size() - 1;
  }

  unsigned int
  SolidFractionHistory::add_window(const double lower,
                                   const double upper,
                                   const SolidificationPath &path,
                                   const std::vector<EnthalpyRelation> &relations,
                                   const std::vector<double> &metal_volume,
                                   const double reference_capacity)
  {
    if (!(lower < upper))
      throw SolverError("solid-fraction history: window [" + std::to_string(lower) + ", " +
                        std::to_string(upper) + "] is empty");
    const auto low  = thresholds(upper, path, relations, metal_volume, reference_capacity);
    const auto high = thresholds(lower, path, relations, metal_volume, reference_capacity);
    std::vector<std::pair<double, double>> window(low.size());
    for (std::size_t k = 0; k < low.size(); ++k)
      window[k] = { low[k], high[k] };
    window_thresholds.push_back(window);
    return window_thresholds.size() - 1;
  }

  void
  SolidFractionHistory::initialize(const double t,
                                   const double *y,
                                   const Vector &partition,
                                   std::vector<Vector> &fraction_time,
                                   std::vector<Vector> &window_time) const
  {
    fraction_time.resize(fraction_thresholds.size());
    for (std::size_t f = 0; f < fraction_thresholds.size(); ++f)
    {
      fraction_time[f].reinit(partition, true);
      for (std::size_t k = 0; k < fraction_thresholds[f].size(); ++k)
        fraction_time[f].begin()[k] = y[k] <= fraction_thresholds[f][k] ? t : -1.;
    }
    window_time.resize(window_thresholds.size());
    for (auto &v : window_time)
    {
      v.reinit(partition, true);
      v = 0.;
    }
  }

  void
  SolidFractionHistory::update(const double t0,
                               const double t1,
                               const double *y0,
                               const double *y1,
                               std::vector<Vector> &fraction_time,
                               std::vector<Vector> &window_time) const
  {
    const double h = t1 - t0;
    for (std::size_t f = 0; f < fraction_thresholds.size(); ++f)
    {
      double *time = fraction_time[f].begin();
      for (std::size_t k = 0; k < fraction_thresholds[f].size(); ++k)
      {
        const double threshold = fraction_thresholds[f][k];
        if (time[k] < 0. && y1[k] <= threshold)
          time[k] = y0[k] <= threshold ? t0 : t0 + (y0[k] - threshold) / (y0[k] - y1[k]) * h;
      }
    }
    for (std::size_t w = 0; w < window_thresholds.size(); ++w)
    {
      double *time = window_time[w].begin();
      for (std::size_t k = 0; k < window_thresholds[w].size(); ++k)
      {
        const auto [low, high] = window_thresholds[w][k];
        if (!std::isfinite(low))
          continue;
        const double a = std::min(y0[k], y1[k]), b = std::max(y0[k], y1[k]);
        if (b > a)
          time[k] += h * std::max(0., std::min(b, high) - std::max(a, low)) / (b - a);
        else if (a >= low && a <= high)
          time[k] += h;
      }
    }
  }
} // namespace hottear::macro
