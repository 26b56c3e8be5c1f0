#pragma once

// What the stepping engine's source files share (step_engine.cc,
// step_engine_events.cc); not part of the interface.

#include <micro/mechanics/step_record.h>
#include <micro/topology/topology.h>

#include <sstream>
#include <string>
#include <vector>

namespace hottear::micro
{
  namespace step_engine_detail
  {
    /** The load path ends here (not an error): why, and how to report it. */
    struct RunEnded
    {
      RunStatus status;
      std::string reason;
    };

    inline std::string
    at_step(const unsigned step, const double strain, const double time)
    {
      std::ostringstream s;
      s << "step " << step << " (t = " << time << " s, strain " << strain << "): ";
      return s.str();
    }

    /**
     * Rate of change of every channel's half-width, dh/dt = (V_b - V_a) . n / 2;
     * under a macroscopic load (@p image = D F, else null) grain b's image
     * across a periodic side moves by D F o more.
     */
    inline std::vector<double>
    closure_rates(const Topology &topology,
                  const NetworkSolution &solution,
                  const Eigen::Matrix2d *image = nullptr)
    {
      std::vector<double> rate(topology.n_channels());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        rate[c] =
            0.5 * (solution.grain_velocity[ch.grains[1]] - solution.grain_velocity[ch.grains[0]])
                      .dot(ch.normal);
        if (image && ch.offset.squaredNorm() != 0)
          rate[c] += 0.5 * (*image * ch.offset).dot(ch.normal);
      }
      return rate;
    }

    /** Closure-location trials allowed in one step before giving up. */
    constexpr unsigned max_location_trials = 60;
  } // namespace step_engine_detail
} // namespace hottear::micro
