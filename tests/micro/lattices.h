#pragma once

// Nuclei on regular lattices for the tests.

#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <cmath>

namespace hottear::micro::testing
{
  /**
   * Hexagonal lattice of spacing @p s with the box sides through grain
   * centres: n_x spacings wide, n_y rows high (rows s sqrt(3)/2 apart). With
   * @p periodic the right column and top row are left out (they are images
   * of the left column and bottom row).
   */
  inline Nuclei
  hexagonal_lattice(const unsigned n_x, const unsigned n_y, const double s, const bool periodic)
  {
    Nuclei nuclei;
    const double dy = s * std::sqrt(3.) / 2;
    nuclei.box      = Box{ n_x * s, n_y * dy };
    for (unsigned r = 0; r <= n_y; ++r)
    {
      if (periodic && r == n_y)
        break;
      const bool odd = r % 2;
      for (unsigned c = 0; c <= n_x; ++c)
      {
        const double x = (odd ? 0.5 * s : 0.) + c * s;
        if (x > nuclei.box.width || (periodic && x >= nuclei.box.width))
          continue;
        nuclei.positions.emplace_back(x, r * dy);
      }
    }
    nuclei.orientations = random_orientations(nuclei.n_nuclei(), 1);
    return nuclei;
  }

  /**
   * Square lattice of spacing @p a, n x n grains. With @p through_centres
   * the box sides run through the nuclei ((n+1)^2 nuclei, quarter cells at
   * the corners); otherwise the nuclei sit at cell centres.
   */
  inline Nuclei
  square_lattice(const unsigned n, const double a, const bool through_centres)
  {
    Nuclei nuclei;
    nuclei.box = Box{ n * a, n * a };
    if (through_centres)
    {
      for (unsigned j = 0; j <= n; ++j)
        for (unsigned i = 0; i <= n; ++i)
          nuclei.positions.emplace_back(i * a, j * a);
    }
    else
      for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
          nuclei.positions.emplace_back((i + 0.5) * a, (j + 0.5) * a);
    nuclei.orientations = random_orientations(nuclei.n_nuclei(), 1);
    return nuclei;
  }

  /** A box RVE of @p n random hard-core grains (D_av = 100 um) from @p seed. */
  inline Topology
  random_box_rve(const unsigned n, const std::uint64_t seed)
  {
    RandomNucleiParameters p;
    p.n_grains = n;
    p.seed     = seed;
    return tessellate(generate_random_nuclei(p), BoundaryKind::box);
  }

  /** Runs @p f and returns the message of the exception of type E it throws ("" if none). */
  template <typename E, typename F>
  std::string
  message_of(F &&f)
  {
    try
    {
      f();
    }
    catch (const E &e)
    {
      return e.what();
    }
    return "";
  }
} // namespace hottear::micro::testing
