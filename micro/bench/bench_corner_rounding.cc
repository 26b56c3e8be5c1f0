// Measurement: what Gibbs-Thomson corner rounding changes (docs/theory.md section 8).
//
//   bench_corner_rounding [--grains N] [--seed S] [--model scheil|lever|back-diffusion]
//                         [--gamma G]
//
// Cools a random box RVE of N grains (D_av = 100 um, seed S, default alloy,
// -1 K/s, 1 K steps) with corner rounding to gs = 0.90, 0.95, 0.98 and
// prints one Markdown row per target: temperature, r_c = Gamma/(T_L - T),
// the smallest effective (capped) arc, the solid the corners remove (as a
// solid fraction), the relative shortening of the films, and K_xx with sharp
// corners, rounded corners, and rounded corners with the pipe radius from
// the corners (all at the rounded RVE's triangles). Then the same ratios for
// a regular hexagonal array (spacing 100 um, box) at the same g and r_c, and
// for a sensitivity check with r_c 100 times larger. --gamma replaces the
// Gibbs-Thomson coefficient (e.g. 1.45e-7 = gamma_sl / Delta S_f).

#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solid/solid_state.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace
{
  using namespace hottear::micro;

  /** Hexagonal lattice of spacing s, box sides through grain centres (as the tests). */
  Nuclei
  hexagonal(const unsigned n_x, const unsigned n_y, const double s)
  {
    Nuclei nuclei;
    const double dy = s * std::sqrt(3.) / 2;
    nuclei.box      = Box{ n_x * s, n_y * dy };
    for (unsigned r = 0; r <= n_y; ++r)
      for (unsigned c = 0; c <= n_x; ++c)
      {
        const double x = (r % 2 ? 0.5 * s : 0.) + c * s;
        if (x <= nuclei.box.width)
          nuclei.positions.emplace_back(x, r * dy);
      }
    nuclei.orientations = random_orientations(nuclei.n_nuclei(), 1);
    return nuclei;
  }

  /** Removed solid (fraction of the box), smallest arc, mean relative film shortening. */
  void
  corner_statistics(const Topology &topology,
                    const SolidState &state,
                    double &removed,
                    double &smallest,
                    double &shortening)
  {
    removed  = 0;
    smallest = INFINITY;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      for (const RoundedCorner &c : rounded_corners(topology, state, g))
      {
        removed += c.area;
        if (c.radius > 0)
          smallest = std::min(smallest, c.radius);
      }
    removed /= topology.box.area();
    const SolidFaces faces = solid_faces(topology, state);
    double sharp = 0, film = 0;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      for (unsigned side = 0; side < 2; ++side)
      {
        sharp += faces.channel[c][side].length();
        film += faces.film[c][side].length();
      }
    shortening = 1 - film / sharp;
  }

  /** K_xx for the three variants of @p state: sharp, rounded, rounded with pipes. */
  std::array<double, 3>
  permeabilities(const Topology &topology, SolidState state, const std::vector<char> &bridged)
  {
    const MechanicsParameters mechanics;
    std::array<double, 3> K{};
    SolidState sharp = state;
    sharp.corner_radius.clear();
    sharp.pipe_radius_from_corners = false;
    K[0] =
        compute_permeability(topology, sharp, mechanics, 1, { { true, false } }, bridged).K(0, 0);
    state.pipe_radius_from_corners = false;
    K[1] =
        compute_permeability(topology, state, mechanics, 1, { { true, false } }, bridged).K(0, 0);
    state.pipe_radius_from_corners = true;
    K[2] =
        compute_permeability(topology, state, mechanics, 1, { { true, false } }, bridged).K(0, 0);
    return K;
  }
} // namespace

int
main(int argc, char **argv)
{
  unsigned n_grains = 200, seed = 1;
  std::string model = "back-diffusion";
  double gamma      = 2.4e-7;
  for (int k = 1; k + 1 < argc; k += 2)
  {
    if (!std::strcmp(argv[k], "--grains"))
      n_grains = std::stoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--seed"))
      seed = std::stoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--model"))
      model = argv[k + 1];
    else if (!std::strcmp(argv[k], "--gamma"))
      gamma = std::stod(argv[k + 1]);
    else
    {
      std::fprintf(stderr, "unknown option %s\n", argv[k]);
      return 1;
    }
  }
  RandomNucleiParameters p;
  p.n_grains              = n_grains;
  p.seed                  = seed;
  const Topology topology = tessellate(generate_random_nuclei(p), BoundaryKind::box);
  const Topology hexagons = tessellate(hexagonal(10, 12, 100e-6), BoundaryKind::box);
  RveSolidificationParameters parameters;
  parameters.model                           = model == "scheil"  ? SolidificationModel::scheil
                                               : model == "lever" ? SolidificationModel::lever
                                                                  : SolidificationModel::back_diffusion;
  parameters.alloy.gibbs_thomson_coefficient = gamma;
  parameters.corners.enabled                 = true;

  std::printf("%u grains, seed %u, %s, Gamma = %g K m\n\n", n_grains, seed, model.c_str(), gamma);
  std::printf("| gs | T (K) | r_c (nm) | smallest arc (nm) | removed solid | film shortening | K "
              "sharp (m^2) | "
              "K rounded / sharp - 1 | K with pipes / sharp - 1 | hexagons: removed | hexagons: K "
              "rounded / "
              "sharp - 1 | hexagons: with pipes | hexagons, r_c x 100: removed | K rounded | with "
              "pipes |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const double target : { 0.90, 0.95, 0.98 })
  {
    RveSolidification rve(topology, parameters);
    CoolingParameters cooling;
    cooling.target_solid_fraction = target;
    cool_to_solid_fraction(rve, cooling);
    const SolidState &state = rve.solid_state();
    const double r_c        = state.corner_radius.at(0);
    double removed, smallest, shortening;
    corner_statistics(topology, state, removed, smallest, shortening);
    const auto K = permeabilities(topology, state, rve.bridged());

    // The hexagonal array at the same g and r_c, and at 100 r_c.
    std::array<double, 2> hex_removed{};
    std::array<std::array<double, 3>, 2> hex_K{};
    for (unsigned scale = 0; scale < 2; ++scale)
    {
      SolidState hex = uniform_solid_state(hexagons, target);
      hex.corner_radius.assign(hexagons.n_vertices(), r_c * (scale ? 100 : 1));
      double s, l;
      corner_statistics(hexagons, hex, hex_removed[scale], s, l);
      hex_K[scale] = permeabilities(hexagons, hex, {});
    }
    std::printf("| %.2f | %.2f | %.2f | %.3g | %.3g | %.3g | %.4g | %.3g | %.3g | %.3g | %.3g | "
                "%.3g | %.3g | %.3g | "
                "%.3g |\n",
                rve.solid_fraction(),
                rve.temperature(),
                r_c * 1e9,
                smallest * 1e9,
                removed,
                shortening,
                K[0],
                K[1] / K[0] - 1,
                K[2] / K[0] - 1,
                hex_removed[0],
                hex_K[0][1] / hex_K[0][0] - 1,
                hex_K[0][2] / hex_K[0][0] - 1,
                hex_removed[1],
                hex_K[1][1] / hex_K[1][0] - 1,
                hex_K[1][2] / hex_K[1][0] - 1);
  }
  return 0;
}
