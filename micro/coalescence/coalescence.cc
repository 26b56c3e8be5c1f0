#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/coalescence/coalescence.h>
#include <micro/tessellation/union_find.h>

#include <algorithm>
#include <cmath>
#include <deque>

namespace hottear::micro
{
  double
  misorientation(const double theta_a, const double theta_b)
  {
    const double period = M_PI / 3;
    double d            = std::fmod(std::abs(theta_a - theta_b), period);
    return std::min(d, period - d);
  }

  double
  grain_boundary_energy(const double theta, const CoalescenceParameters &p)
  {
    if (theta <= 0)
      return 0;
    if (theta >= p.cutoff_angle)
      return p.high_angle_energy;
    const double t = theta / p.cutoff_angle;
    return p.high_angle_energy * t * (1 - std::log(t));
  }

  bool
  is_attractive(const double theta, const CoalescenceParameters &p)
  {
    return grain_boundary_energy(theta, p) < 2 * p.solid_liquid_energy;
  }

  double
  bridging_undercooling(const double theta, const CoalescenceParameters &p)
  {
    const double excess = grain_boundary_energy(theta, p) - 2 * p.solid_liquid_energy;
    return excess > 0 ? excess / (p.entropy_of_fusion * p.boundary_thickness) : 0;
  }

  void
  check_coalescence(const CoalescenceParameters &p)
  {
    const auto positive = [](const char *entry, const double value, const char *unit) {
      if (!(value > 0))
        throw InputError(std::string(entry) + " = " + format_number(value) + ": it must be positive (" + unit + ").");
    };
    positive("Material/Coalescence distance", p.coalescence_distance, "m");
    positive("Solidification/Boundary thickness", p.boundary_thickness, "m");
    positive("Solidification/High-angle boundary energy", p.high_angle_energy, "J/m^2");
    positive("Solidification/Solid-liquid energy", p.solid_liquid_energy, "J/m^2");
    positive("Solidification/Entropy of fusion", p.entropy_of_fusion, "J/(m^3 K)");
    if (!(p.cutoff_angle > 0 && p.cutoff_angle <= M_PI / 6))
      throw InputError("Solidification/Cut-off angle = " + format_number(p.cutoff_angle) +
                       ": it must lie in (0, pi/6] radians (the largest 2-D misorientation is 30 degrees).");
  }

  PercolationStatistics
  percolation_statistics(const Topology &topology, const std::vector<char> &bridged, const unsigned feeding_sides)
  {
    if (bridged.size() != topology.n_channels())
      throw std::invalid_argument("percolation_statistics: one bridged flag per channel expected");
    PercolationStatistics s;

    UnionFind grains(topology.n_grains());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (bridged[c])
        grains.unite(topology.channels[c].grains[0], topology.channels[c].grains[1]);
    std::vector<unsigned> size(topology.n_grains(), 0);
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      ++size[grains.find(g)];
    unsigned largest = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      if (size[g] > 0)
      {
        ++s.n_clusters;
        largest = std::max(largest, size[g]);
      }
    s.largest_cluster_fraction = topology.n_grains() ? double(largest) / topology.n_grains() : 0;

    // Liquid network: vertices joined by liquid channels.
    const unsigned n_vertices = topology.n_vertices();
    std::vector<std::vector<std::pair<unsigned, unsigned>>> adjacent(n_vertices); // (channel, other end)
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!bridged[c])
      {
        ++s.n_liquid_channels;
        const auto &v = topology.channels[c].vertices;
        adjacent[v[0]].emplace_back(c, v[1]);
        adjacent[v[1]].emplace_back(c, v[0]);
      }
    const bool periodic = topology.boundary == BoundaryKind::periodic;
    const double wrap_tolerance = 0.25 * std::min(topology.box.width, topology.box.height);
    std::vector<unsigned> component(n_vertices, invalid_index);
    std::vector<Point> unwrapped(n_vertices, Point::Zero());
    std::vector<char> fed;
    for (unsigned start = 0; start < n_vertices; ++start)
    {
      if (component[start] != invalid_index || adjacent[start].empty())
        continue;
      const unsigned id = static_cast<unsigned>(fed.size());
      fed.push_back(0);
      std::deque<unsigned> queue{ start };
      component[start] = id;
      unwrapped[start] = topology.vertices[start].position;
      while (!queue.empty())
      {
        const unsigned v = queue.front();
        queue.pop_front();
        if (!periodic && (topology.vertices[v].sides & feeding_sides))
          fed[id] = 1;
        for (const auto &[c, w] : adjacent[v])
        {
          // The channel's end points are unwrapped in grain a's frame.
          const Channel &ch   = topology.channels[c];
          const bool v_is_i   = ch.vertices[0] == v;
          const Point step    = v_is_i ? ch.end_points[1] - ch.end_points[0] : ch.end_points[0] - ch.end_points[1];
          const Point reached = unwrapped[v] + step;
          if (component[w] == invalid_index)
          {
            component[w] = id;
            unwrapped[w] = reached;
            queue.push_back(w);
          }
          else if (periodic && (unwrapped[w] - reached).norm() > wrap_tolerance)
            fed[id] = 1; // reached again one period away: the component wraps around
        }
      }
    }
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!bridged[c] && !fed[component[topology.channels[c].vertices[0]]])
        ++s.n_isolated_channels;
    s.isolated_channel_fraction = s.n_liquid_channels ? double(s.n_isolated_channels) / s.n_liquid_channels : 0;
    return s;
  }
} // namespace hottear::micro
