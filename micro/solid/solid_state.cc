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

  namespace
  {
    /** A convex polygon whose edge k (from point k to k+1) carries a face label. */
    struct LabelledPolygon
    {
      std::vector<Point> points;
      std::vector<unsigned> labels;
    };

    /**
     * Keeps the part of @p polygon with n.(p - origin) <= offset; the new
     * edge along the clip line gets @p label.
     */
    LabelledPolygon
    clip(const LabelledPolygon &polygon, const Point &origin, const Point &n, const double offset, const unsigned label)
    {
      LabelledPolygon out;
      const std::size_t m = polygon.points.size();
      for (std::size_t k = 0; k < m; ++k)
      {
        const Point &p = polygon.points[k], &q = polygon.points[(k + 1) % m];
        const double dp = n.dot(p - origin) - offset, dq = n.dot(q - origin) - offset;
        if (dp <= 0)
        {
          out.points.push_back(p);
          out.labels.push_back(polygon.labels[k]);
        }
        if ((dp <= 0) != (dq <= 0))
        {
          const Point x = p + (dp / (dp - dq)) * (q - p);
          out.points.push_back(x);
          // Entering the kept side continues the old edge; leaving starts the clip edge.
          out.labels.push_back(dp <= 0 ? label : polygon.labels[k]);
        }
      }
      return out;
    }

    /**
     * The faces of grain @p gi's solid: the cell clipped by the half-planes
     * at sqrt(g_k) H_k from the nucleus. @p segment[k] is face k (start,
     * end, counter-clockwise) when @p present[k]; a face whose offset line
     * lies beyond its neighbours' intersection has vanished.
     */
    void
    solid_segments(const Topology &topology,
                   const SolidState &state,
                   const unsigned gi,
                   std::vector<std::array<Point, 2>> &segment,
                   std::vector<char> &present)
    {
      const Grain &grain  = topology.grains[gi];
      const std::size_t m = grain.corners.size();
      LabelledPolygon solid;
      solid.points = grain.corners;
      solid.labels.resize(m);
      for (std::size_t k = 0; k < m; ++k)
        solid.labels[k] = static_cast<unsigned>(k); // a face at g = 1 (or H = 0) is its cell edge
      for (std::size_t k = 0; k < m; ++k)
      {
        const Point d    = grain.corners[(k + 1) % m] - grain.corners[k];
        const Point n    = Point(d.y(), -d.x()).normalized();
        const auto &edge = grain.edges[k];
        const double g   = edge.is_boundary ? state.face_solid_fraction[edge.index] : state.channel_solid_fraction[edge.index];
        const double H   = n.dot(grain.corners[k] - grain.nucleus);
        solid = clip(solid, grain.nucleus, n, std::sqrt(g) * H, static_cast<unsigned>(k));
      }
      // Each face k is at most one edge of the convex solid.
      segment.assign(m, { Point::Zero(), Point::Zero() });
      present.assign(m, 0);
      const std::size_t s = solid.points.size();
      for (std::size_t e = 0; e < s; ++e)
      {
        segment[solid.labels[e]] = { solid.points[e], solid.points[(e + 1) % s] };
        present[solid.labels[e]] = 1;
      }
    }
  } // namespace

  SolidFaces
  solid_faces(const Topology &topology, const SolidState &state)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    SolidFaces faces;
    faces.channel.assign(topology.n_channels(), {});
    faces.boundary_length.assign(topology.n_boundary_faces(), 0);
    for (unsigned gi = 0; gi < topology.n_grains(); ++gi)
    {
      const Grain &grain  = topology.grains[gi];
      const std::size_t m = grain.corners.size();
      std::vector<std::array<Point, 2>> segment;
      std::vector<char> present;
      solid_segments(topology, state, gi, segment, present);
      for (std::size_t k = 0; k < m; ++k)
      {
        const auto &edge = grain.edges[k];
        if (edge.is_boundary)
        {
          faces.boundary_length[edge.index] = present[k] ? (segment[k][1] - segment[k][0]).norm() : 0.;
          continue;
        }
        const Channel &c = topology.channels[edge.index];
        // Grain a walks i -> j in its own frame; grain b walks j -> i and
        // sits at its nucleus + offset in a's frame.
        const bool is_a = c.grains[0] != c.grains[1]
                            ? c.grains[0] == gi
                            : (grain.corners[k] - c.end_points[0]).norm() <= 1e-9 * c.length;
        const Point shift = is_a ? Point::Zero() : c.offset;
        FaceExtent extent;
        if (present[k])
        {
          const double s0 = (segment[k][0] + shift - c.end_points[0]).dot(c.tangent);
          const double s1 = (segment[k][1] + shift - c.end_points[0]).dot(c.tangent);
          extent          = { std::min(s0, s1), std::max(s0, s1) };
        }
        else
        {
          // Vanished: an empty face at the foot of the nucleus on the edge.
          const double foot = (grain.nucleus + shift - c.end_points[0]).dot(c.tangent);
          extent            = { foot, foot };
        }
        faces.channel[edge.index][is_a ? 0 : 1] = extent;
      }
    }
    return faces;
  }

  std::vector<Point>
  solid_polygon(const Topology &topology, const SolidState &state, const unsigned grain_index)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    std::vector<std::array<Point, 2>> segment;
    std::vector<char> present;
    solid_segments(topology, state, grain_index, segment, present);
    std::vector<Point> polygon;
    for (std::size_t k = 0; k < segment.size(); ++k)
      if (present[k])
        polygon.push_back(segment[k][0]);
    return polygon;
  }
} // namespace hottear::micro
