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
    /** SVG stroke-dasharray ("6,4"); empty: a solid line. */
    std::string dash;
  };

  /** How the axes of a line plot are drawn. */
  struct PlotOptions
  {
    /**
     * Logarithmic y axis (ticks at powers of ten); points with y <= 0 are
     * left out. For curves spanning decades (a locking RVE's stress).
     */
    bool log_y = false;
  };

  /**
   * Writes a line plot (axes with ticks, labels; the legend below the x
   * axis, one line per curve) of @p curves to an SVG file, atomically.
   * Empty curves are skipped; an all-empty plot still gets its axes.
   */
  void
  write_curve_svg(const std::vector<PlotCurve> &curves,
                  const std::string &x_label,
                  const std::string &y_label,
                  const std::string &title,
                  const std::string &file_name,
                  const PlotOptions &options = {});

  /**
   * Does @p curves span more than @p decades decades of positive y (the
   * largest over the smallest positive value)? Suggests PlotOptions::log_y.
   */
  bool
  spans_decades(const std::vector<PlotCurve> &curves, double decades = 3);
} // namespace hottear::micro
