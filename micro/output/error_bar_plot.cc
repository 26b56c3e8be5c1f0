#include <micro/output/atomic_file.h>
#include <micro/output/plot_axes.h>
#include <micro/output/error_bar_plot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  using internal::label_of;
  using internal::ticks;

  void
  write_error_bar_svg(const std::vector<ErrorBarCurve> &curves,
                      const std::string &x_label,
                      const std::string &y_label,
                      const std::string &title,
                      const std::string &file_name,
                      const bool log_y)
  {
    const auto usable = [&](const double x, const double y)
    { return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0); };
    const auto bar = [](const ErrorBarCurve &c, const std::size_t k)
    { return k < c.half_width.size() && std::isfinite(c.half_width[k]) ? c.half_width[k] : 0.; };
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    for (const ErrorBarCurve &c : curves)
      for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
        if (usable(c.x[k], c.y[k]))
        {
          x_lo             = std::min(x_lo, c.x[k]);
          x_hi             = std::max(x_hi, c.x[k]);
          const double low = c.y[k] - bar(c, k);
          y_lo             = std::min(y_lo, log_y ? std::log10(low > 0 ? low : c.y[k]) : low);
          y_hi = std::max(y_hi, log_y ? std::log10(c.y[k] + bar(c, k)) : c.y[k] + bar(c, k));
        }
    if (!(x_lo <= x_hi))
      x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
    if (log_y)
    {
      y_lo = std::floor(y_lo);
      y_hi = std::max(std::ceil(y_hi), y_lo + 1);
    }
    // A margin so the outermost points and bars are not on the frame.
    const double x_pad =
        x_hi > x_lo ? 0.05 * (x_hi - x_lo) : std::max(std::abs(x_lo) * 0.05, 1e-30);
    const double y_pad = log_y         ? 0.
                         : y_hi > y_lo ? 0.08 * (y_hi - y_lo)
                                       : std::max(std::abs(y_lo) * 0.05, 1e-30);
    x_lo -= x_pad, x_hi += x_pad, y_lo -= y_pad, y_hi += y_pad;

    const double W = 640, left = 100, right = 20, top = 40, ph = 320, pw = W - left - right;
    const double legend_top = top + ph + 52;
    const double H          = legend_top + 16 * curves.size() + 8;
    const auto X = [&](const double x) { return left + pw * (x - x_lo) / (x_hi - x_lo); };
    // On a log axis the plot works with log10(y); values <= 0 go to the bottom.
    const auto Y = [&](const double y)
    {
      const double a = log_y ? (y > 0 ? std::log10(y) : y_lo) : y;
      return top + ph * (1 - (std::max(a, y_lo) - y_lo) / (y_hi - y_lo));
    };

    AtomicFile file(file_name);
    auto &out = file.stream();
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"13\">" << title
        << "</text>\n"
        << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (const double t : ticks(x_lo, x_hi))
      out << "<line x1=\"" << X(t) << "\" y1=\"" << top + ph << "\" x2=\"" << X(t) << "\" y2=\""
          << top << "\" stroke=\"#ddd\"/><text x=\"" << X(t) << "\" y=\"" << top + ph + 16
          << "\" text-anchor=\"middle\">" << label_of(t) << "</text>\n";
    const std::vector<double> y_ticks = internal::y_axis_ticks(y_lo, y_hi, log_y);
    for (const double t : y_ticks)
      out << "<line x1=\"" << left << "\" y1=\"" << Y(t) << "\" x2=\"" << left + pw << "\" y2=\""
          << Y(t) << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << Y(t) + 4
          << "\" text-anchor=\"end\">" << label_of(t) << "</text>\n";
    out << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 38
        << "\" text-anchor=\"middle\">" << x_label << "</text>\n<text transform=\"translate(18,"
        << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << y_label
        << (log_y ? " (log scale)" : "") << "</text>\n";
    for (std::size_t n = 0; n < curves.size(); ++n)
    {
      const ErrorBarCurve &c = curves[n];
      out << "<polyline fill=\"none\" stroke=\"" << c.colour << "\" stroke-width=\"1.5\" points=\"";
      for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
        if (usable(c.x[k], c.y[k]))
          out << X(c.x[k]) << ',' << Y(c.y[k]) << ' ';
      out << "\"/>\n";
      for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
      {
        if (!usable(c.x[k], c.y[k]))
          continue;
        const double x = X(c.x[k]);
        if (bar(c, k) > 0)
        {
          const double lo = Y(c.y[k] - bar(c, k)), hi = Y(c.y[k] + bar(c, k));
          out << "<path d=\"M" << x << ',' << lo << " V" << hi << " M" << x - 4 << ',' << lo << " H"
              << x + 4 << " M" << x - 4 << ',' << hi << " H" << x + 4 << "\" stroke=\"" << c.colour
              << "\" stroke-width=\"1.2\" fill=\"none\"/>\n";
        }
        out << "<circle cx=\"" << x << "\" cy=\"" << Y(c.y[k]) << "\" r=\"3\" fill=\"" << c.colour
            << "\"/>\n";
      }
      const double ly = legend_top + 16 * n;
      out << "<line x1=\"" << left + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + 40
          << "\" y2=\"" << ly - 4 << "\" stroke=\"" << c.colour
          << "\" stroke-width=\"1.5\"/><circle cx=\"" << left + 25 << "\" cy=\"" << ly - 4
          << "\" r=\"3\" fill=\"" << c.colour << "\"/><text x=\"" << left + 46 << "\" y=\"" << ly
          << "\">" << c.label << " (bars: 95 % CI)</text>\n";
    }
    out << "</svg>\n";
    file.commit();
  }
} // namespace hottear::micro
