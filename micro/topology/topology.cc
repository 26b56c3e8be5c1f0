#include <micro/base/exceptions.h>
#include <micro/topology/topology.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace hottear::micro
{
  double
  cell_area(const Topology &topology, const unsigned g)
  {
    const auto &corners = topology.grains[g].corners;
    double twice        = 0;
    for (std::size_t k = 0; k < corners.size(); ++k)
    {
      const Point &p = corners[k];
      const Point &q = corners[(k + 1) % corners.size()];
      twice += p.x() * q.y() - q.x() * p.y();
    }
    return 0.5 * twice;
  }

  double
  triangle_height(const Topology &topology, const ElementaryTriangle &t)
  {
    return t.is_boundary ? topology.boundary_faces[t.edge].height
                         : topology.channels[t.edge].height;
  }

  double
  triangle_area(const Topology &topology, const ElementaryTriangle &t)
  {
    const double base =
        t.is_boundary ? topology.boundary_faces[t.edge].length : topology.channels[t.edge].length;
    return 0.5 * base * triangle_height(topology, t);
  }

  int
  euler_characteristic(const Topology &topology)
  {
    const int n_faces =
        static_cast<int>(topology.n_grains()) + (topology.boundary == BoundaryKind::box ? 1 : 0);
    return static_cast<int>(topology.n_vertices()) -
           static_cast<int>(topology.n_channels() + topology.n_boundary_faces()) + n_faces;
  }

  Channel
  make_channel(const unsigned a,
               const unsigned b,
               const Point &nucleus_a,
               const Point &nucleus_b,
               const std::array<unsigned, 2> &vertices,
               const std::array<Point, 2> &end_points,
               const Point &offset)
  {
    Channel channel;
    const Point d      = nucleus_b - nucleus_a;
    channel.grains     = { a, b };
    channel.vertices   = vertices;
    channel.end_points = end_points;
    channel.normal     = d.normalized();
    channel.tangent    = Point(-channel.normal.y(), channel.normal.x());
    channel.height     = 0.5 * d.norm();
    channel.length     = (end_points[1] - end_points[0]).norm();
    channel.offset     = offset;
    return channel;
  }

  void
  count_grains_at_vertices(Topology &topology)
  {
    for (auto &v : topology.vertices)
      v.n_grains = 0;
    for (const auto &grain : topology.grains)
      for (const unsigned v : grain.vertices)
        ++topology.vertices[v].n_grains;
  }

  void
  build_elementary_triangles(Topology &topology)
  {
    topology.triangles.clear();
    topology.triangles.reserve(2 * topology.channels.size() + topology.boundary_faces.size());
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      for (const auto &edge : topology.grains[g].edges)
      {
        topology.triangles.push_back({ g, edge.index, edge.is_boundary });
      }
  }

  void
  check_topology(const Topology &topology)
  {
    const auto fail = [](const std::string &what)
    { throw TessellationError("invalid grain network: " + what); };
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const auto &channel = topology.channels[c];
      for (const unsigned g : channel.grains)
        if (g >= topology.n_grains())
          fail("channel " + std::to_string(c) + " refers to grain " + std::to_string(g));
      for (const unsigned v : channel.vertices)
        if (v >= topology.n_vertices())
          fail("channel " + std::to_string(c) + " refers to vertex " + std::to_string(v));
      if (channel.vertices[0] == channel.vertices[1])
        fail("channel " + std::to_string(c) + " between grains " +
             std::to_string(channel.grains[0]) + " and " + std::to_string(channel.grains[1]) +
             " starts and ends at vertex " + std::to_string(channel.vertices[0]));
      if (!(channel.length > 0) || !(channel.height >= 0))
        fail("channel " + std::to_string(c) + " has length " + std::to_string(channel.length) +
             " and height " + std::to_string(channel.height));
    }
    std::vector<unsigned> sightings(topology.n_channels(), 0);
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto &grain = topology.grains[g];
      if (grain.vertices.size() < 3 || grain.edges.size() != grain.vertices.size() ||
          grain.corners.size() != grain.vertices.size())
        fail("grain " + std::to_string(g) + " has " + std::to_string(grain.vertices.size()) +
             " corners and " + std::to_string(grain.edges.size()) + " edges");
      const std::size_t m = grain.edges.size();
      for (std::size_t k = 0; k < m; ++k)
      {
        // A corner is its vertex, moved by whole periods for periodic RVEs.
        const Point d      = grain.corners[k] - topology.vertices[grain.vertices[k]].position;
        const double scale = std::max(topology.box.width, topology.box.height);
        const Point period =
            topology.boundary == BoundaryKind::periodic
                ? Point(std::round(d.x() / topology.box.width) * topology.box.width,
                        std::round(d.y() / topology.box.height) * topology.box.height)
                : Point(0, 0);
        if ((d - period).norm() > 1e-12 * scale)
          fail("grain " + std::to_string(g) + " has corner " + std::to_string(k) +
               " away from its vertex " + std::to_string(grain.vertices[k]));
        const unsigned u = grain.vertices[k], w = grain.vertices[(k + 1) % m];
        const auto &edge = grain.edges[k];
        if (edge.is_boundary)
        {
          if (edge.index >= topology.n_boundary_faces() ||
              topology.boundary_faces[edge.index].grain != g)
            fail("grain " + std::to_string(g) + " lists boundary face " +
                 std::to_string(edge.index) + " that is not its own");
        }
        else
        {
          if (edge.index >= topology.n_channels())
            fail("grain " + std::to_string(g) + " lists channel " + std::to_string(edge.index));
          const auto &channel = topology.channels[edge.index];
          // Grain a walks its channel from i to j, grain b from j to i.
          const bool as_a =
              channel.grains[0] == g && channel.vertices[0] == u && channel.vertices[1] == w;
          const bool as_b =
              channel.grains[1] == g && channel.vertices[1] == u && channel.vertices[0] == w;
          if (!as_a && !as_b)
            fail("grain " + std::to_string(g) + " lists channel " + std::to_string(edge.index) +
                 " between grains " + std::to_string(channel.grains[0]) + " and " +
                 std::to_string(channel.grains[1]) + " with vertices " + std::to_string(u) + ", " +
                 std::to_string(w) + " that do not match it");
          ++sightings[edge.index];
        }
      }
      if (!(cell_area(topology, g) > 0))
        fail("grain " + std::to_string(g) + " has a cell of area " +
             std::to_string(cell_area(topology, g)) + " m^2 (corners not counter-clockwise)");
    }
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (sightings[c] != 2)
        fail("channel " + std::to_string(c) + " is listed by " + std::to_string(sightings[c]) +
             " grains instead of 2");
  }
} // namespace hottear::micro
