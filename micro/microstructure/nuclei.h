#pragma once

#include <micro/base/box.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hottear::micro
{
  /**
   * The nuclei of an RVE: one per grain, instantaneous nucleation. Positions
   * in metres inside the closed box; orientation angles theta in [0, pi/3)
   * (radians, for the misorientation of grain boundaries).
   */
  struct Nuclei
  {
    Box box;
    std::vector<Point> positions;
    std::vector<double> orientations;

    unsigned
    n_nuclei() const
    {
      return static_cast<unsigned>(positions.size());
    }
  };

  /** How to draw random nuclei (spec granular-model.md, section 1.1). */
  struct RandomNucleiParameters
  {
    /** Number of grains N (>= 1). */
    unsigned n_grains = 200;
    /** Mean grain diameter D_av in metres; sets the square box edge L_V from L_V^2 = N pi D_av^2
     * / 4. */
    double mean_grain_diameter = 100e-6;
    /** Hard-core minimum separation of two nuclei, as a fraction of D_av (0 = Poisson points). */
    double minimum_separation = 0.3;
    /** Seed of the random stream: the same seed gives the same nuclei bit for bit. */
    std::uint64_t seed = 1;
  };

  /** Edge L_V of the square box holding @p n_grains grains of mean diameter @p mean_grain_diameter.
   */
  double
  box_edge_for(unsigned n_grains, double mean_grain_diameter);

  /**
   * Random hard-core nuclei by random sequential addition, bit-reproducible
   * from the seed, numbered along a Hilbert curve (neighbouring grains get
   * nearby numbers). Throws InputError for bad parameters or when the
   * separation cannot be met.
   */
  Nuclei
  generate_random_nuclei(const RandomNucleiParameters &parameters);

  /**
   * Reads nuclei positions (metres) from a CSV file: one "x,y" per line, an
   * optional header line of non-numeric text, '#' comments and blank lines
   * ignored. The box is given, not inferred. Orientations are drawn from
   * @p seed. Throws InputError naming the file and line for a missing file,
   * a wrong column count, a non-finite value or a nucleus outside the box.
   */
  Nuclei
  read_nuclei_csv(const std::string &file_name, const Box &box, std::uint64_t seed);

  /**
   * Checks nuclei given by a caller (box, finiteness, inside the box).
   * @p origin names the source in messages (a file name or "nuclei").
   */
  void
  check_nuclei(const Nuclei &nuclei, const std::string &origin);

  /** Draws the grain orientations in [0, pi/3) from @p seed (stream 1). */
  std::vector<double>
  random_orientations(unsigned n, std::uint64_t seed);
} // namespace hottear::micro
