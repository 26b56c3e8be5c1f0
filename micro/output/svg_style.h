#pragma once

// Colours and round numbers shared by the RVE pictures (rve_pictures.cc,
// step_pictures.cc), so a cluster has the same colour in both.

#include <array>
#include <cmath>
#include <sstream>
#include <string>

namespace hottear::micro::svg_style
{
  /** Largest 1, 2 or 5 times a power of ten not above @p value (> 0). */
  inline double
  round_down(const double value)
  {
    const double power = std::pow(10., std::floor(std::log10(value)));
    for (const double f : { 5., 2., 1. })
      if (f * power <= value * (1 + 1e-12))
        return f * power;
    return power;
  }

  /** Scale-bar length: 1, 2 or 5 times a power of ten, about a fifth of @p extent. */
  inline double
  nice_length(const double extent)
  {
    return round_down(extent / 5);
  }

  /** A muted colour from a hue wheel; @p hue in [0, 1). */
  inline std::string
  hue_colour(const double hue)
  {
    const double h = 6 * (hue - std::floor(hue)); // 0..6
    const double c = 0.35, base = 0.55;
    const double x                                   = c * (1 - std::abs(std::fmod(h, 2.) - 1));
    const std::array<std::array<double, 3>, 6> table = {
      { { c, x, 0 }, { x, c, 0 }, { 0, c, x }, { 0, x, c }, { x, 0, c }, { c, 0, x } }
    };
    const auto &rgb = table[static_cast<int>(h) % 6];
    std::ostringstream s;
    s << "rgb(";
    for (int k = 0; k < 3; ++k)
      s << static_cast<int>(255 * (base + rgb[k])) << (k < 2 ? "," : ")");
    return s.str();
  }

  /** Fill of a single grain (a cluster of one) when grains are shaded by cluster. */
  inline const char *
  single_grain_fill()
  {
    return "rgb(215,215,215)";
  }

  /**
   * Fill of the cluster whose smallest grain is @p smallest_grain: golden-ratio
   * hues, so clusters with nearby numbers (usually neighbours) differ.
   */
  inline std::string
  cluster_fill(const unsigned smallest_grain)
  {
    return hue_colour(std::fmod(smallest_grain * 0.6180339887498949, 1.0));
  }
} // namespace hottear::micro::svg_style
