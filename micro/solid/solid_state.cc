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
    if (!state.corner_radius.empty())
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        for (const RoundedCorner &corner : rounded_corners(topology, state, g))
          solid -= corner.area;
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

    /** The solid of one grain: its faces (sharp and flat parts) and rounded corners. */
    struct GrainSolid
    {
      /** Per cell edge k: face k from its start to its end (counter-clockwise) when present[k]. */
      std::vector<std::array<Point, 2>> segment;
      std::vector<char> present;
      /** Per cell edge: the flat part of face k (segment minus the cuts of its rounded corners). */
      std::vector<std::array<Point, 2>> flat;
      /** The rounded corners, the one before the first present face first. */
      std::vector<RoundedCorner> corners;
      /** Per rounded corner: its cell corners (more than one where faces vanished). */
      std::vector<std::vector<unsigned>> corner_vertices;
    };

    /**
     * The faces of grain @p gi's solid: the cell clipped by the half-planes
     * at sqrt(g_k) H_k from the nucleus. A face whose offset line lies
     * beyond its neighbours' intersection has vanished. With corner radii in
     * @p state, every corner of the clipped polygon is then rounded.
     */
    GrainSolid
    grain_solid(const Topology &topology, const SolidState &state, const unsigned gi)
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
      // Each face k is at most one side of the convex solid, but clipping
      // along a line through existing points (g = 1, or H = 0) can leave it
      // in collinear pieces: consecutive edges with one label are one face.
      GrainSolid result;
      result.segment.assign(m, { Point::Zero(), Point::Zero() });
      result.present.assign(m, 0);
      const std::size_t s = solid.points.size();
      std::size_t first   = 0; // an edge that starts a face
      while (first < s && solid.labels[first] == solid.labels[(first + s - 1) % s])
        ++first;
      if (first == s) // a single label all round: cannot happen for a cell
        first = 0;
      for (std::size_t n = 0; n < s; ++n)
      {
        const std::size_t e = (first + n) % s;
        const unsigned k    = solid.labels[e];
        const Point &q      = solid.points[(e + 1) % s];
        if (n > 0 && k == solid.labels[(e + s - 1) % s])
          result.segment[k][1] = q;
        else
          result.segment[k] = { solid.points[e], q };
        result.present[k] = 1;
      }
      result.flat = result.segment;
      if (state.corner_radius.empty())
        return result;

      assert(state.corner_radius.size() == topology.n_vertices());
      std::vector<unsigned> faces;
      for (unsigned k = 0; k < m; ++k)
        if (result.present[k])
          faces.push_back(k);
      const std::size_t n = faces.size();
      for (std::size_t f = 0; f < n && n >= 3; ++f)
      {
        const unsigned before = faces[(f + n - 1) % n], after = faces[f];
        const auto &a = result.segment[before], &b = result.segment[after];
        const double L_before = (a[1] - a[0]).norm(), L_after = (b[1] - b[0]).norm();
        RoundedCorner corner;
        corner.start = corner.end = b[0];
        // The cell corners between the two faces: before + 1 ... after in
        // the cell's numbering (corner k starts edge k); more than one where
        // faces in between vanished.
        std::vector<unsigned> vertices;
        for (unsigned k = (before + 1) % m;; k = (k + 1) % m)
        {
          vertices.push_back(grain.vertices[k]);
          if (k == after)
            break;
        }
        if (L_before > 0 && L_after > 0)
        {
          const Point t_before = (a[1] - a[0]) / L_before, t_after = (b[1] - b[0]) / L_after;
          // Turning angle pi - theta of the convex (counter-clockwise) contour.
          const double turn = std::atan2(t_before.x() * t_after.y() - t_before.y() * t_after.x(),
                                         t_before.dot(t_after));
          corner.angle      = M_PI - turn;
          double nominal    = 0;
          for (const unsigned v : vertices)
            nominal += state.corner_radius[v] / vertices.size();
          // The arc takes at most half of either face.
          const double half_angle_tan = std::tan(0.5 * corner.angle);
          const double cap            = 0.5 * std::min(L_before, L_after) * half_angle_tan;
          if (turn > 0 && turn < M_PI && std::isfinite(half_angle_tan))
          {
            corner.radius = std::min(nominal, cap);
            corner.cut    = corner.radius / half_angle_tan;
            corner.start  = b[0] - corner.cut * t_before;
            corner.end    = b[0] + corner.cut * t_after;
            corner.centre = corner.start + corner.radius * Point(-t_before.y(), t_before.x());
            corner.area   = rounded_corner_area(corner.radius, corner.angle);
          }
        }
        result.flat[before][1] = corner.start;
        result.flat[after][0]  = corner.end;
        result.corners.push_back(corner);
        result.corner_vertices.push_back(std::move(vertices));
      }
      return result;
    }

    /** Where segment @p p of grain a (b unless @p is_a) lies along channel @p c, from vertex i. */
    FaceExtent
    extent_along(const Channel &c, const bool is_a, const std::array<Point, 2> &p)
    {
      const Point shift = is_a ? Point::Zero() : c.offset;
      const double s0   = (p[0] + shift - c.end_points[0]).dot(c.tangent);
      const double s1   = (p[1] + shift - c.end_points[0]).dot(c.tangent);
      return { std::min(s0, s1), std::max(s0, s1) };
    }
  } // namespace

  SolidFaces
  solid_faces(const Topology &topology, const SolidState &state)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    const bool rounded = !state.corner_radius.empty();
    SolidFaces faces;
    faces.channel.assign(topology.n_channels(), {});
    faces.boundary_length.assign(topology.n_boundary_faces(), 0);
    if (rounded)
      faces.film.assign(topology.n_channels(), {});
    // Per vertex: sum and number of the arcs of the grains meeting there.
    std::vector<double> radius_sum(rounded ? topology.n_vertices() : 0, 0);
    std::vector<unsigned> n_arcs(radius_sum.size(), 0);
    for (unsigned gi = 0; gi < topology.n_grains(); ++gi)
    {
      const Grain &grain     = topology.grains[gi];
      const std::size_t m    = grain.corners.size();
      const GrainSolid solid = grain_solid(topology, state, gi);
      for (std::size_t k = 0; k < solid.corners.size(); ++k)
        for (const unsigned v : solid.corner_vertices[k])
        {
          radius_sum[v] += solid.corners[k].radius;
          ++n_arcs[v];
        }
      for (std::size_t k = 0; k < m; ++k)
      {
        const auto &edge = grain.edges[k];
        if (edge.is_boundary)
        {
          faces.boundary_length[edge.index] =
              solid.present[k] ? (solid.segment[k][1] - solid.segment[k][0]).norm() : 0.;
          continue;
        }
        const Channel &c = topology.channels[edge.index];
        // Grain a walks i -> j in its own frame; grain b walks j -> i and
        // sits at its nucleus + offset in a's frame.
        const bool is_a = c.grains[0] != c.grains[1]
                            ? c.grains[0] == gi
                            : (grain.corners[k] - c.end_points[0]).norm() <= 1e-9 * c.length;
        FaceExtent extent, film;
        if (solid.present[k])
        {
          extent = extent_along(c, is_a, solid.segment[k]);
          film   = extent_along(c, is_a, solid.flat[k]);
        }
        else
        {
          // Vanished: an empty face at the foot of the nucleus on the edge.
          const Point shift = is_a ? Point::Zero() : c.offset;
          const double foot = (grain.nucleus + shift - c.end_points[0]).dot(c.tangent);
          extent = film = { foot, foot };
        }
        faces.channel[edge.index][is_a ? 0 : 1] = extent;
        if (rounded)
          faces.film[edge.index][is_a ? 0 : 1] = film;
      }
    }
    if (rounded && state.pipe_radius_from_corners)
    {
      faces.pipe_radius.assign(topology.n_channels(), 0);
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        for (const unsigned v : topology.channels[c].vertices)
          if (n_arcs[v] > 0)
            faces.pipe_radius[c] += 0.5 * radius_sum[v] / n_arcs[v];
    }
    return faces;
  }

  ChannelOverlap
  film_overlap(const SolidFaces &faces,
               const unsigned channel,
               const double delta_t,
               const ChannelOverlap &overlap)
  {
    if (faces.film.empty())
      return overlap;
    ChannelOverlap film = channel_overlap(faces.film[channel][0], faces.film[channel][1], delta_t);
    // Arcs that ate both faces whole: the minimum overlap of the L_c -> 0
    // rule is taken from the sharp faces.
    if (film.L <= 0)
      film.L = overlap.L;
    return film;
  }

  ChannelMaterial
  channel_material(const ChannelMaterial &material, const SolidFaces &faces, const unsigned channel)
  {
    if (faces.pipe_radius.empty())
      return material;
    ChannelMaterial m = material;
    m.pipe_radius     = faces.pipe_radius[channel];
    return m;
  }

  double
  rounded_corner_area(const double radius, const double angle)
  {
    assert(angle > 0 && angle < M_PI);
    return radius * radius * (1 / std::tan(0.5 * angle) - 0.5 * (M_PI - angle));
  }

  std::vector<RoundedCorner>
  rounded_corners(const Topology &topology, const SolidState &state, const unsigned grain)
  {
    return grain_solid(topology, state, grain).corners;
  }

  std::vector<Point>
  solid_polygon(const Topology &topology, const SolidState &state, const unsigned grain_index)
  {
    assert(state.channel_solid_fraction.size() == topology.n_channels() &&
           state.face_solid_fraction.size() == topology.n_boundary_faces());
    const GrainSolid solid = grain_solid(topology, state, grain_index);
    std::vector<Point> polygon;
    if (solid.corners.empty())
    {
      for (std::size_t k = 0; k < solid.segment.size(); ++k)
        if (solid.present[k])
          polygon.push_back(solid.segment[k][0]);
      return polygon;
    }
    for (const RoundedCorner &corner : solid.corners)
    {
      polygon.push_back(corner.start);
      if (!(corner.radius > 0))
        continue;
      // The arc from start to end, turning by pi - theta about the centre.
      const double turn       = M_PI - corner.angle;
      const unsigned n_pieces = std::max(1u, static_cast<unsigned>(std::ceil(turn / (M_PI / 36))));
      const Point from        = corner.start - corner.centre;
      for (unsigned p = 1; p < n_pieces; ++p)
      {
        const double a = turn * p / n_pieces;
        polygon.push_back(corner.centre + Point(std::cos(a) * from.x() - std::sin(a) * from.y(),
                                                std::sin(a) * from.x() + std::cos(a) * from.y()));
      }
      polygon.push_back(corner.end);
    }
    return polygon;
  }
} // namespace hottear::micro
