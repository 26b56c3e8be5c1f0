#include <micro/base/exceptions.h>
#include <micro/solid/solid_state.h>

#include <cassert>
#include <cmath>
#include <sstream>

namespace hottear::micro
{
  SolidState
  uniform_solid_state(const Topology &topology, const double g)
  {
    if (!(g > 0 && g <= 1))
    {
      std::ostringstream s;
      s << "Solid fraction = " << g << ": it must lie in (0, 1].";
      throw InputError(s.str());
    }
    SolidState state;
    state.channel_solid_fraction.assign(topology.n_channels(), g);
    state.face_solid_fraction.assign(topology.n_boundary_faces(), g);
    return state;
  }

  double
  half_width(const double height, const double g)
  {
    return height * (1 - std::sqrt(g));
  }

  double
  interface_length(const double length, const double g)
  {
    return length * std::sqrt(g);
  }

  double
  solid_fraction(const Topology &topology, const SolidState &state)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    double solid = 0;
    for (const auto &t : topology.triangles)
      solid += triangle_area(topology, t) * (t.is_boundary ? state.face_solid_fraction[t.edge]
                                                           : state.channel_solid_fraction[t.edge]);
    return solid / topology.box.area();
  }

  std::vector<Point>
  solid_polygon(const Topology &topology, const SolidState &state, const unsigned grain_index)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    const Grain &grain  = topology.grains[grain_index];
    const std::size_t m = grain.corners.size();
    std::vector<Point> normals(m);
    std::vector<double> offsets(m);
    for (std::size_t k = 0; k < m; ++k)
    {
      const Point d    = grain.corners[(k + 1) % m] - grain.corners[k];
      normals[k]       = Point(d.y(), -d.x()).normalized();
      const auto &edge = grain.edges[k];
      const double gk  = edge.is_boundary ? state.face_solid_fraction[edge.index]
                                          : state.channel_solid_fraction[edge.index];
      const double H   = normals[k].dot(grain.corners[k] - grain.nucleus);
      offsets[k]       = std::sqrt(gk) * H;
    }
    std::vector<Point> polygon(m);
    for (std::size_t k = 0; k < m; ++k)
    {
      // Corner k joins edge k-1 and edge k: solve n_a.x = o_a, n_b.x = o_b
      // (x relative to the nucleus).
      const std::size_t a = (k + m - 1) % m, b = k;
      const double det = normals[a].x() * normals[b].y() - normals[a].y() * normals[b].x();
      if (std::abs(det) < 1e-12)
      {
        // Straight corner: both offset lines pass through the scaled corner.
        const double scale = std::abs(offsets[a]) > 0
                                 ? offsets[a] / normals[a].dot(grain.corners[k] - grain.nucleus)
                                 : 0;
        polygon[k]         = grain.nucleus + scale * (grain.corners[k] - grain.nucleus);
        continue;
      }
      const Point x((offsets[a] * normals[b].y() - offsets[b] * normals[a].y()) / det,
                    (normals[a].x() * offsets[b] - normals[b].x() * offsets[a]) / det);
      polygon[k] = grain.nucleus + x;
    }
    return polygon;
  }
} // namespace hottear::micro
