#pragma once

// Private to micro/output: the axis ticks and labels both SVG chart writers
// (curve_plot, error_bar_plot) draw.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace hottear::micro::internal
{
  /** About five round tick values covering [lo, hi]. */
  inline std::vector<double>
  ticks(const double lo, const double hi)
  {
    const double span = hi - lo;
    const double raw  = span / 5;
    const double mag  = std::pow(10., std::floor(std::log10(raw)));
    double step       = mag;
    for (const double m : { 1., 2., 5., 10. })
      if (m * mag >= raw)
      {
        step = m * mag;
        break;
      }
    std::vector<double> t;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
      t.push_back(std::abs(v) < 1e-12 * span ? 0. : v);
    return t;
  }

  /**
   * Ticks of a y axis spanning [lo, hi] in axis units: round values, or on a
   * logarithmic axis (lo, hi are then decimal exponents) powers of ten, at
   * most about eight.
   */
  inline std::vector<double>
  y_axis_ticks(const double lo, const double hi, const bool log_y)
  {
    if (!log_y)
      return ticks(lo, hi);
    std::vector<double> t;
    const int step = std::max(1, static_cast<int>(std::ceil((hi - lo) / 8)));
    for (int e = static_cast<int>(lo); e <= static_cast<int>(hi); e += step)
      t.push_back(std::pow(10., e));
    return t;
  }

  /** A tick label: four significant digits. */
  inline std::string
  label_of(const double v)
  {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
  }
} // namespace hottear::micro::internal
