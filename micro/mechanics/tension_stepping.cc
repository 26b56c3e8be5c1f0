#include <micro/mechanics/tension_stepping.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hottear::micro
{
  std::vector<double>
  bridging_undercoolings(const Topology &topology, const CoalescenceParameters &parameters)
  {
    std::vector<double> undercooling(topology.n_channels(), 0);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const Channel &ch = topology.channels[c];
      undercooling[c] =
          bridging_undercooling(misorientation(topology.grains[ch.grains[0]].orientation,
                                               topology.grains[ch.grains[1]].orientation),
                                parameters);
    }
    return undercooling;
  }

  std::vector<double>
  half_widths(const Topology &topology,
              const SolidState &solid,
              const SolidFaces &faces,
              const NetworkState &state)
  {
    std::vector<double> h(topology.n_channels());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      h[c] = channel_geometry(topology, solid, faces, state, c).h;
    return h;
  }

  std::vector<double>
  mechanical_openings(const Topology &topology, const NetworkState &state)
  {
    std::vector<double> opening(topology.n_channels());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const Channel &ch    = topology.channels[c];
      const Point relative = state.displacement[ch.grains[1]] - state.displacement[ch.grains[0]] +
                             state.displacement_gradient * ch.offset;
      opening[c] = 0.5 * relative.dot(ch.normal);
    }
    return opening;
  }

  std::string
  balance_failure(const NetworkSolution &solution, const double tolerance)
  {
    if (solution.mass_imbalance <= tolerance && solution.force_imbalance <= tolerance)
      return {};
    std::ostringstream m;
    const unsigned v = solution.worst_mass_vertex;
    m << "the balances cannot be restored (mass imbalance " << solution.mass_imbalance;
    if (solution.mass_imbalance > tolerance && v != invalid_index)
    {
      m << " at vertex " << v;
      if (v == solution.datum_vertex)
        m << ", the pressure datum of the periodic network: its balance is the volume rate of "
             "the whole network";
      else if (v < solution.sealed_root.size() && solution.sealed_root[v] == v)
        m << ", the pinned root of a sealed liquid pocket: the pocket's volume changes although "
             "its pressure moves no grain";
    }
    m << ", force imbalance " << solution.force_imbalance << " against " << tolerance
      << "; componentwise backward error " << solution.initial_componentwise_backward_error
      << " before and " << solution.componentwise_backward_error << " after "
      << solution.refinement_steps << " refinement steps): the run stops before writing this step";
    return m.str();
  }

  std::vector<char>
  faces_slid_past(const Topology &topology,
                  const SolidState &solid,
                  const SolidFaces &faces,
                  const NetworkState &state)
  {
    std::vector<char> slid(topology.n_channels(), 0);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!state.bridged[c])
      {
        // A face that solidified away (strongly non-uniform g) has no
        // overlap to lose: the element's L_c -> 0 rule covers it anyway.
        const ChannelOverlap o = channel_geometry(topology, solid, faces, state, c).overlap;
        slid[c]                = o.L_c <= 0 && o.L_a > 0 && o.L_b > 0;
      }
    return slid;
  }

  std::string
  slid_too_far(const Topology &topology,
               const SolidState &solid,
               const SolidFaces &faces,
               const NetworkState &state,
               const double mean_grain_diameter)
  {
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (state.bridged[c])
        continue;
      const ChannelGeometry g = channel_geometry(topology, solid, faces, state, c);
      const double slip       = std::abs(g.relative_displacement.dot(topology.channels[c].tangent));
      if (slip <= std::max(g.overlap.L, 0.25 * mean_grain_diameter))
        continue;
      std::ostringstream m;
      m << "grains " << topology.channels[c].grains[0] << " and " << topology.channels[c].grains[1]
        << " have slid past each other (channel " << c << ", tangential displacement " << slip
        << " m, face length " << g.overlap.L
        << " m, beyond a quarter grain diameter): the neighbours have changed";
      return m.str();
    }
    return {};
  }
} // namespace hottear::micro
