#include <micro/output/atomic_file.h>
#include <micro/output/plot_axes.h>
#include <micro/output/curve_plot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  using internal::label_of;
  using internal::ticks;

  bool
  spans_decades(const std::vector<PlotCurve> &curves, const double decades)
  {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (const PlotCurve &c : curves)
      for (const double y : c.y)
        if (std::isfinite(y) && y > 0)
          lo = std::min(lo, y), hi = std::max(hi, y);
    return hi > 0 && hi / lo > std::pow(10., decades);
  }

  void
  write_curve_svg(const std::vector<PlotCurve> &curves,
                  const std::string &x_label,
                  const std::string &y_label,
                  const std::string &title,
                  const std::string &file_name,
                  const PlotOptions &options)
  {
    const bool log_y  = options.log_y;
    const auto usable = [&](const double x, const double y)
    { return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0); };
    // On a log axis the plot works with log10(y).
    const auto to_axis = [&](const double y) { return log_y ? std::log10(y) : y; };
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    for (const PlotCurve &c : curves)
      for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
        if (usable(c.x[k], c.y[k]))
        {
          x_lo = std::min(x_lo, c.x[k]);
          x_hi = std::max(x_hi, c.x[k]);
          y_lo = std::min(y_lo, to_axis(c.y[k]));
          y_hi = std::max(y_hi, to_axis(c.y[k]));
        }
    if (!(x_lo <= x_hi))
      x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
    if (log_y)
    {
      y_lo = std::floor(y_lo);
      y_hi = std::max(std::ceil(y_hi), y_lo + 1);
    }
    else
    {
      y_lo = std::min(y_lo, 0.);
      y_hi = std::max(y_hi, 0.);
    }
    if (x_hi - x_lo <= 0)
      x_hi = x_lo + 1;
    if (y_hi - y_lo <= 0)
      y_hi = y_lo + 1;
    if (!log_y)
      y_hi += 0.05 * (y_hi - y_lo);

    unsigned n_curves = 0;
    for (const PlotCurve &c : curves)
      n_curves += c.x.empty() ? 0 : 1;
    const double W = 640, left = 90, right = 20, top = 40, ph = 320, pw = W - left - right;
    const double legend_top = top + ph + 52;
    const double H          = legend_top + 16 * n_curves + 8;
    const auto X = [&](const double x) { return left + pw * (x - x_lo) / (x_hi - x_lo); };
    const auto Y            = [&](const double y)
    { return top + ph * (1 - (to_axis(y) - y_lo) / (y_hi - y_lo)); };

    AtomicFile file(file_name);
    auto &out = file.stream();
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << title << "</text>\n"
        << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (const double t : ticks(x_lo, x_hi))
      out << "<line x1=\"" << X(t) << "\" y1=\"" << top + ph << "\" x2=\"" << X(t) << "\" y2=\"" << top
          << "\" stroke=\"#ddd\"/><text x=\"" << X(t) << "\" y=\"" << top + ph + 16
          << "\" text-anchor=\"middle\">" << label_of(t) << "</text>\n";
    const std::vector<double> y_ticks = internal::y_axis_ticks(y_lo, y_hi, log_y);
    for (const double t : y_ticks)
      out << "<line x1=\"" << left << "\" y1=\"" << Y(t) << "\" x2=\"" << left + pw << "\" y2=\"" << Y(t)
          << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << Y(t) + 4
          << "\" text-anchor=\"end\">" << label_of(t) << "</text>\n";
    out << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 38
        << "\" text-anchor=\"middle\">" << x_label << "</text>\n<text transform=\"translate(18,"
        << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << y_label
        << (log_y ? " (log scale)" : "") << "</text>\n";
    unsigned n_legend = 0;
    for (const PlotCurve &c : curves)
    {
      if (c.x.empty())
        continue;
      const std::string dash = c.dash.empty() ? "" : " stroke-dasharray=\"" + c.dash + "\"";
      out << "<polyline fill=\"none\" stroke=\"" << c.colour << "\" stroke-width=\"1.8\"" << dash
          << " points=\"";
      for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
        if (usable(c.x[k], c.y[k]))
          out << X(c.x[k]) << ',' << Y(c.y[k]) << ' ';
      out << "\"/>\n";
      const double ly = legend_top + 16 * n_legend++;
      out << "<line x1=\"" << left + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + 40
          << "\" y2=\"" << ly - 4 << "\" stroke=\"" << c.colour << "\" stroke-width=\"1.8\"" << dash
          << "/><text x=\"" << left + 46 << "\" y=\"" << ly << "\">" << c.label << "</text>\n";
    }
    out << "</svg>\n";
    file.commit();
  }
} // namespace hottear::micro
