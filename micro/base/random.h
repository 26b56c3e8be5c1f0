#pragma once

#include <cstdint>
#include <random>

namespace hottear::micro
{
  /**
   * Seeded random stream that gives the same numbers on every platform and
   * standard library: std::mt19937_64 is fully specified by the standard,
   * while std::uniform_real_distribution is not, so the conversion to
   * doubles is done here (53 random bits -> [0, 1)).
   */
  class RandomStream
  {
  public:
    /** Stream number @p stream lets one seed feed independent streams. */
    explicit RandomStream(const std::uint64_t seed, const std::uint64_t stream = 0)
        : engine(seed ^ (0x9E3779B97F4A7C15ull * (stream + 1)))
    {
    }

    /** Uniform double in [0, 1). */
    double
    uniform()
    {
      return static_cast<double>(engine() >> 11) * 0x1.0p-53;
    }

    /** Uniform double in [a, b). */
    double
    uniform(const double a, const double b)
    {
      return a + (b - a) * uniform();
    }

  private:
    std::mt19937_64 engine;
  };
} // namespace hottear::micro
