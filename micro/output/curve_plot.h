#pragma once

#include <string>
#include <vector>

namespace hottear::micro
{
  /** One curve of a line plot. */
  struct PlotCurve
  {
    std::vector<double> x, y;
    std::string label;
    /** SVG colour. */
    std::string colour = "#1f4e9e";
  };

  /**
   * Writes a line plot (axes with ticks, labels, legend) of @p curves to an
   * SVG file, atomically. Empty curves are skipped; an all-empty plot still
   * gets its axes.
   */
  void
  write_curve_svg(const std::vector<PlotCurve> &curves,
                  const std::string &x_label,
                  const std::string &y_label,
                  const std::string &title,
                  const std::string &file_name);
} // namespace hottear::micro
