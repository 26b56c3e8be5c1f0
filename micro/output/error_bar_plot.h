#pragma once

#include <string>
#include <vector>

namespace hottear::micro
{
  /** Points with a symmetric error bar (e.g. mean and 95 % confidence half-width). */
  struct ErrorBarCurve
  {
    std::vector<double> x, y;
    /** Half-width of each bar; NaN: no bar (the point alone, e.g. one sample). */
    std::vector<double> half_width;
    std::string label;
    /** SVG colour. */
    std::string colour = "#1f4e9e";
  };

  /**
   * Writes a plot of @p curves (points joined by lines, with vertical
   * error bars; legend below the x axis) to an SVG file, atomically.
   * Points with a non-finite x or y are left out; the axes cover the bars.
   * With @p log_y the y axis is logarithmic (ticks at powers of ten),
   * points with y <= 0 are left out and bars reaching below zero are cut
   * at the bottom of the axis.
   */
  void
  write_error_bar_svg(const std::vector<ErrorBarCurve> &curves,
                      const std::string &x_label,
                      const std::string &y_label,
                      const std::string &title,
                      const std::string &file_name,
                      bool log_y = false);
} // namespace hottear::micro
