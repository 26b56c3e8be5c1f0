// Voronoi tessellation clipped to the box.
//
// The nuclei near each side are mirrored across it. A mirror image never
// owns a point of the box (every point inside is at least as close to the
// original), so the Delaunay triangulation of nuclei + mirrors has, for each
// nucleus, exactly its clipped Voronoi cell: the bisector of a nucleus and
// its own mirror is the side itself. Which nuclei need mirrors is checked
// after triangulating (a cell corner beyond a side means a missing mirror)
// and the set grows until none is missing. Nuclei lying on a side have no
// distinct mirror; their (symmetric) cells are clipped to the box
// explicitly (Sutherland-Hodgman), which also creates the corner vertices
// and the side vertices that are not circumcentres.

#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>
#include <micro/tessellation/union_find.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace hottear::micro::internal
{
  namespace
  {
    using Kernel     = CGAL::Exact_predicates_inexact_constructions_kernel;
    using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
    using FaceBase   = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
    using Tds        = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
    using Delaunay   = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
    using CgalPoint  = Kernel::Point_2;

    /**
     * Vertex info: k >= 0 is nucleus k; k < 0 encodes an image:
     * -(4 n + s + 1) is the mirror of nucleus n across side s, and
     * far_point marks the far points that bound every cell.
     */
    constexpr int far_point = std::numeric_limits<int>::min();

    int
    mirror_info(const unsigned nucleus, const Side s)
    {
      return -static_cast<int>(4 * nucleus + static_cast<unsigned>(s) + 1);
    }

    bool
    is_mirror_of(const int info, const unsigned nucleus, Side &side)
    {
      if (info >= 0 || info == far_point)
        return false;
      const unsigned code = static_cast<unsigned>(-info - 1);
      side                = static_cast<Side>(code % 4);
      return code / 4 == nucleus;
    }

    Point
    mirror(const Point &p, const Box &box, const Side s)
    {
      switch (s)
      {
      case Side::left:
        return Point(-p.x(), p.y());
      case Side::right:
        return Point(2 * box.width - p.x(), p.y());
      case Side::bottom:
        return Point(p.x(), -p.y());
      case Side::top:
      default:
        return Point(p.x(), 2 * box.height - p.y());
      }
    }

    /**
     * Inserts points with their info by CGAL's range insertion (spatial sort
     * with a local, fixed-seed generator: the same points give the same
     * triangulation on every call). Points that CGAL merges with an earlier
     * one are an error: check_distinct rules out coincident nuclei, so only a
     * mirror rounding onto a point could do it.
     */
    void
    insert_points(Delaunay &triangulation, const std::vector<std::pair<CgalPoint, int>> &points)
    {
      const auto n_before = triangulation.number_of_vertices();
      triangulation.insert(points.begin(), points.end());
      if (triangulation.number_of_vertices() != n_before + points.size())
        throw TessellationError("box tessellation: " +
                                std::to_string(n_before + points.size() -
                                               triangulation.number_of_vertices()) +
                                " mirror images coincide with other points after rounding");
    }

    /** Puts @p p exactly on every side it is within @p tol of; returns the side bits. */
    unsigned
    snap_to_sides(Point &p, const Box &box, const double tol)
    {
      unsigned bits = 0;
      for (const Side s : all_sides)
        if (std::abs(box.distance_inside(p, s)) <= tol)
        {
          bits |= side_bit(s);
          if (s == Side::left || s == Side::right)
            p.x() = box.side_coordinate(s);
          else
            p.y() = box.side_coordinate(s);
        }
      return bits;
    }

    /** A corner of a cell while it is being clipped. */
    struct RingPoint
    {
      Point position;
      int face_class = -1; // circumcentre class, or -1 for a point made by clipping
      unsigned sides = 0;
      // What lies across the edge that ends at this point: a nucleus (>= 0),
      // an image or far point (vertex info < 0), or a side (boundary_label).
      long long incoming = 0;
      // Delaunay edge the arriving edge is dual to (3 face + index, the
      // smaller of its two faces); invalid for edges made by clipping.
      unsigned incoming_edge = invalid_index;
    };

    constexpr long long boundary_label_base = static_cast<long long>(1) << 40;

    long long
    boundary_label(const Side s)
    {
      return boundary_label_base + static_cast<long long>(s);
    }

    /** Sutherland-Hodgman step against one side (points on the side count as inside). */
    std::vector<RingPoint>
    clip(const std::vector<RingPoint> &ring, const Box &box, const Side s, const double tol)
    {
      std::vector<RingPoint> out;
      const std::size_t n = ring.size();
      for (std::size_t k = 0; k < n; ++k)
      {
        const RingPoint &a = ring[k];
        const RingPoint &b = ring[(k + 1) % n];
        const double da    = box.distance_inside(a.position, s);
        const double db    = box.distance_inside(b.position, s);
        const bool ina = da >= -tol, inb = db >= -tol;
        const auto crossing = [&]()
        {
          RingPoint c;
          const auto t = da / (da - db);
          c.position   = a.position + t * (b.position - a.position);
          c.sides      = snap_to_sides(c.position, box, tol) | side_bit(s);
          if (s == Side::left || s == Side::right)
            c.position.x() = box.side_coordinate(s);
          else
            c.position.y() = box.side_coordinate(s);
          return c;
        };
        if (ina && inb)
          out.push_back(b);
        else if (ina && !inb)
        {
          RingPoint c     = crossing();
          c.incoming      = b.incoming;
          c.incoming_edge = b.incoming_edge;
          out.push_back(c);
        }
        else if (!ina && inb)
        {
          RingPoint c = crossing();
          c.incoming  = boundary_label(s);
          out.push_back(c);
          out.push_back(b);
        }
      }
      return out;
    }

    /**
     * Triangulates the nuclei, four far points that bound every cell, and the
     * mirror images the clipped cells need: first those of every nucleus
     * within 3 spacings of a side, then, round after round, those of any
     * nucleus whose cell still reaches beyond a side. Returns the nuclei in
     * insertion (Hilbert) order, the order in which cells are built: the
     * neighbours a cell looks up are then close in memory, and channels are
     * numbered along the curve.
     */
    std::vector<unsigned>
    triangulate_with_mirrors(Delaunay &triangulation,
                             const Nuclei &nuclei,
                             const double spacing,
                             const double side_tol)
    {
      const Box &box   = nuclei.box;
      const unsigned n = nuclei.n_nuclei();
      std::vector<unsigned> order;
      order.reserve(n);
      {
        std::vector<std::pair<CgalPoint, int>> points;
        points.reserve(n + n / 8 + 16);
        for (unsigned k = 0; k < n; ++k)
          points.emplace_back(CgalPoint(nuclei.positions[k].x(), nuclei.positions[k].y()),
                              static_cast<int>(k));
        const double far = 10 * (box.width + box.height);
        for (const auto &[fx, fy] :
             std::array<std::pair<double, double>, 4>{ { { -far, -far },
                                                         { far + box.width, -far },
                                                         { far + box.width, far + box.height },
                                                         { -far, far + box.height } } })
          points.emplace_back(CgalPoint(fx, fy), far_point);
        insert_points(triangulation, points);
        // Random nuclei are numbered along a Hilbert curve already, so the
        // nucleus order is a good order for building cells.
        for (unsigned k = 0; k < n; ++k)
          order.push_back(k);
      }

      std::vector<std::array<bool, 4>> mirrored(n, { false, false, false, false });
      const auto add_mirrors = [&](const std::vector<std::pair<unsigned, Side>> &requests)
      {
        std::vector<std::pair<CgalPoint, int>> points;
        for (const auto &[k, s] : requests)
        {
          if (mirrored[k][static_cast<unsigned>(s)])
            continue;
          mirrored[k][static_cast<unsigned>(s)] = true;
          const Point &p                        = nuclei.positions[k];
          if (box.distance_inside(p, s) == 0)
            continue; // on the side: its mirror is itself
          const Point m = mirror(p, box, s);
          points.emplace_back(CgalPoint(m.x(), m.y()), mirror_info(k, s));
        }
        insert_points(triangulation, points);
        return points.size();
      };
      {
        std::vector<std::pair<unsigned, Side>> requests;
        for (unsigned k = 0; k < n; ++k)
          for (const Side s : all_sides)
            if (box.distance_inside(nuclei.positions[k], s) < 3 * spacing)
              requests.emplace_back(k, s);
        add_mirrors(requests);
      }
      for (unsigned round = 0;; ++round)
      {
        std::vector<std::pair<unsigned, Side>> requests;
        for (auto f = triangulation.finite_faces_begin(); f != triangulation.finite_faces_end();
             ++f)
        {
          const auto c = triangulation.circumcenter(f);
          const Point centre(c.x(), c.y());
          for (const Side s : all_sides)
            if (box.distance_inside(centre, s) < -side_tol)
              for (int i = 0; i < 3; ++i)
              {
                const int info = f->vertex(i)->info();
                if (info >= 0 && !mirrored[info][static_cast<unsigned>(s)])
                  requests.emplace_back(static_cast<unsigned>(info), s);
              }
        }
        if (requests.empty())
          break;
        add_mirrors(requests);
        if (round > 64)
          throw TessellationError("box tessellation: mirror images did not converge after 64 "
                                  "rounds (" +
                                  std::to_string(n) + " nuclei)");
      }
      if (triangulation.number_of_vertices() < n + 4)
        throw TessellationError("box tessellation: CGAL merged " +
                                std::to_string(n + 4 - triangulation.number_of_vertices()) +
                                " nuclei with mirror images (nuclei within rounding of a side)");

      return order;
    }

    /**
     * Delaunay faces numbered (face info), their circumcentres, and classes of
     * faces whose circumcentres coincide (co-circular nuclei, by the exact
     * predicate) or lie within the edge tolerance: one class is one vertex.
     * A class is represented by its smallest face, whose centre is snapped
     * onto the sides it lies on.
     */
    struct FaceClasses
    {
      explicit FaceClasses(const int n) : centres(n), classes(n), sides(n, 0) {}
      std::vector<Point> centres;
      UnionFind classes;
      std::vector<unsigned char> sides;
    };

    FaceClasses
    classify_faces(Delaunay &triangulation,
                   const Box &box,
                   const double tol,
                   const double side_tol,
                   const double spacing)
    {
      int n_faces = 0;
      for (auto f = triangulation.finite_faces_begin(); f != triangulation.finite_faces_end(); ++f)
        f->info() = n_faces++;
      FaceClasses result(n_faces);
      auto &centres = result.centres;
      auto &classes = result.classes;
      for (auto f = triangulation.finite_faces_begin(); f != triangulation.finite_faces_end(); ++f)
      {
        const auto c       = triangulation.circumcenter(f);
        centres[f->info()] = Point(c.x(), c.y());
      }
      for (auto e = triangulation.finite_edges_begin(); e != triangulation.finite_edges_end(); ++e)
      {
        const auto f = e->first;
        const auto g = f->neighbor(e->second);
        if (triangulation.is_infinite(f) || triangulation.is_infinite(g))
          continue;
        // Exactly co-circular nuclei give circumcentres equal up to rounding:
        // ask the exact predicate only for those close enough to be.
        const double gap = (centres[f->info()] - centres[g->info()]).norm();
        if (gap <= tol ||
            (gap <= 1e-6 * spacing &&
             triangulation.side_of_oriented_circle(f, g->vertex(g->index(f))->point(), false) ==
                 CGAL::ON_ORIENTED_BOUNDARY))
          classes.unite(f->info(), g->info());
      }
      // Snapped in place: the centres of non-root faces are not used again.
      for (int f = 0; f < n_faces; ++f)
        if (classes.find(f) == static_cast<unsigned>(f))
          result.sides[f] = static_cast<unsigned char>(snap_to_sides(centres[f], box, side_tol));
      return result;
    }

    /**
     * The cell of nucleus @p k: the ring of its face classes counter-clockwise,
     * each point labelled with what lies across the edge arriving at it (a
     * nucleus, an image, or a side after clipping) and that edge's Delaunay
     * edge; clipped to the box when any corner is on or beyond a side.
     */
    void
    cell_ring(const Delaunay &triangulation,
              const Delaunay::Vertex_handle v,
              const unsigned k,
              FaceClasses &faces,
              const Box &box,
              const double side_tol,
              std::vector<RingPoint> &ring,
              std::vector<RingPoint> &shifted)
    {
      auto f = triangulation.incident_faces(v), done = f;
      ring.clear();
      do
      {
        if (triangulation.is_infinite(f))
          throw TessellationError("box tessellation: nucleus " + std::to_string(k) +
                                  " has an unbounded cell");
        const int i    = f->index(v);
        const auto cls = static_cast<int>(faces.classes.find(f->info()));
        // The edge leaving this corner (counter-clockwise) is dual to the
        // Delaunay edge from v to the vertex cw(i) of this face, which is
        // opposite vertex ccw(i); both its faces name it, take the smaller.
        const int e   = Delaunay::ccw(i);
        const auto g  = f->neighbor(e);
        unsigned edge = 3 * static_cast<unsigned>(f->info()) + e;
        if (!triangulation.is_infinite(g))
          edge = std::min(edge, 3 * static_cast<unsigned>(g->info()) + g->index(f));
        if (ring.empty() || ring.back().face_class != cls)
        {
          RingPoint p;
          p.position   = faces.centres[cls];
          p.face_class = cls;
          p.sides      = faces.sides[cls];
          ring.push_back(p);
        }
        // Temporarily the label of the edge leaving the point.
        ring.back().incoming      = f->vertex(Delaunay::cw(i))->info();
        ring.back().incoming_edge = edge;
      } while (++f != done);
      // A run of one class may wrap around the start of the ring; its
      // leaving edge is the one of its last face, already on the front.
      while (ring.size() > 1 && ring.front().face_class == ring.back().face_class)
        ring.pop_back();
      // Shift the labels to the edge arriving at the next point.
      shifted = ring;
      for (std::size_t j = 0; j < ring.size(); ++j)
      {
        shifted[(j + 1) % ring.size()].incoming      = ring[j].incoming;
        shifted[(j + 1) % ring.size()].incoming_edge = ring[j].incoming_edge;
      }
      ring.swap(shifted);

      const bool inside =
          std::all_of(ring.begin(),
                      ring.end(),
                      [&](const RingPoint &p) { return p.sides == 0 && box.contains(p.position); });
      if (!inside)
        for (const Side s : all_sides)
          ring = clip(ring, box, s, side_tol);
    }

  } // namespace

  Topology
  tessellate_box(const Nuclei &nuclei, const TessellationOptions &options)
  {
    const Box &box   = nuclei.box;
    const unsigned n = nuclei.n_nuclei();

    const double spacing = std::sqrt(box.area() / n);
    const double tol     = options.edge_tolerance * spacing;
    // Side tolerance: circumcentres of a nucleus and its mirror are on the
    // side up to rounding of the mirrored coordinate.
    const double side_tol = std::max(
        tol, 64 * std::numeric_limits<double>::epsilon() * std::max(box.width, box.height));
    check_distinct(nuclei.positions, side_tol, "nuclei");

    Delaunay triangulation;
    const std::vector<unsigned> order =
        triangulate_with_mirrors(triangulation, nuclei, spacing, side_tol);
    FaceClasses face_classes = classify_faces(triangulation, box, tol, side_tol, spacing);
    auto &centres            = face_classes.centres;
    const auto n_faces       = static_cast<unsigned>(centres.size());

    // One pass over the cells in Hilbert order: ring of circumcentre
    // classes, clipped where needed, vertices numbered on first sight,
    // channels created by the first of their two grains and found by the
    // second through the Delaunay edge they are dual to.
    std::vector<Delaunay::Vertex_handle> handles(n);
    for (auto v = triangulation.finite_vertices_begin(); v != triangulation.finite_vertices_end();
         ++v)
      if (v->info() >= 0)
        handles[v->info()] = v;

    Topology topology;
    topology.box      = box;
    topology.boundary = BoundaryKind::box;
    topology.grains.resize(n);
    topology.channels.reserve(3 * static_cast<std::size_t>(n) + 4);
    topology.vertices.reserve(2 * static_cast<std::size_t>(n) + 16);

    std::vector<unsigned> class_vertex(n_faces, invalid_index);
    std::vector<unsigned> edge_channel(3 * static_cast<std::size_t>(n_faces), invalid_index);
    // Vertices on each side, by coordinate along it (merged within tol).
    std::array<std::map<double, unsigned>, 4> side_vertices;
    std::array<unsigned, 4> corner_vertex = {
      invalid_index, invalid_index, invalid_index, invalid_index
    };
    const auto add_vertex = [&](const Point &p, const unsigned sides)
    {
      Vertex vertex;
      vertex.position = p;
      vertex.sides    = sides;
      topology.vertices.push_back(vertex);
      return topology.n_vertices() - 1;
    };
    const auto vertex_of = [&](const RingPoint &p, const unsigned k)
    {
      const unsigned n_bits = __builtin_popcount(p.sides);
      if (n_bits >= 2)
      {
        const unsigned corner = ((p.sides & side_bit(Side::right)) ? 1u : 0u) +
                                ((p.sides & side_bit(Side::top)) ? 2u : 0u);
        if (corner_vertex[corner] == invalid_index)
          corner_vertex[corner] = add_vertex(p.position, p.sides);
        return corner_vertex[corner];
      }
      if (n_bits == 1)
      {
        const Side s   = static_cast<Side>(__builtin_ctz(p.sides));
        const double t = (s == Side::left || s == Side::right) ? p.position.y() : p.position.x();
        auto &on_side  = side_vertices[static_cast<unsigned>(s)];
        // Within the side tolerance: mirrors across the right and top
        // sides (2 L - x) are rounded, so one vertex can arrive twice.
        const auto near = on_side.lower_bound(t - side_tol);
        if (near != on_side.end() && near->first <= t + side_tol)
          return near->second;
        const unsigned created = add_vertex(p.position, p.sides);
        on_side.emplace(t, created);
        return created;
      }
      if (!box.contains(p.position))
        throw TessellationError("box tessellation: cell of nucleus " + std::to_string(k) +
                                " has a corner outside the box");
      auto &vertex = class_vertex[p.face_class];
      if (vertex == invalid_index)
        vertex = add_vertex(p.position, 0);
      return vertex;
    };

    std::vector<RingPoint> ring, shifted;
    std::vector<unsigned> ids, keep;
    for (const unsigned k : order)
    {
      cell_ring(triangulation, handles[k], k, face_classes, box, side_tol, ring, shifted);

      const auto size = static_cast<unsigned>(ring.size());
      ids.resize(size);
      for (unsigned j = 0; j < size; ++j)
        ids[j] = vertex_of(ring[j], k);

      // Drop corners merged with their predecessor (edges shorter than the
      // tolerance), starting where a run of equal vertices begins so that
      // no run wraps around the end of the ring.
      unsigned start = 0;
      while (start < size && ids[start] == ids[(start + size - 1) % size])
        ++start;
      keep.clear();
      for (unsigned step = 0; step < size && start < size; ++step)
      {
        const unsigned j = (start + step) % size;
        if (keep.empty() || ids[keep.back()] != ids[j])
          keep.push_back(j);
      }
      if (keep.size() < 3)
        throw TessellationError("box tessellation: cell of nucleus " + std::to_string(k) +
                                " collapsed to " + std::to_string(keep.size()) +
                                " corners (edge tolerance too large?)");

      Grain &grain      = topology.grains[k];
      grain.nucleus     = nuclei.positions[k];
      grain.position    = nuclei.positions[k];
      grain.orientation = nuclei.orientations[k];
      grain.vertices.reserve(keep.size());
      grain.corners.reserve(keep.size());
      grain.edges.reserve(keep.size());
      for (const unsigned j : keep)
      {
        grain.vertices.push_back(ids[j]);
        grain.corners.push_back(topology.vertices[ids[j]].position);
      }
      const auto m = static_cast<unsigned>(keep.size());
      for (unsigned e = 0; e < m; ++e)
      {
        const unsigned u = grain.vertices[e], w = grain.vertices[(e + 1) % m];
        // The label of the edge arriving at the next kept corner; corners
        // merged away in between carry edges of zero length.
        const RingPoint &next = ring[keep[(e + 1) % m]];
        const long long label = next.incoming;
        const Point &pu = topology.vertices[u].position, &pw = topology.vertices[w].position;
        const unsigned common_sides = topology.vertices[u].sides & topology.vertices[w].sides;
        Grain::Edge edge;
        Side side = Side::left;
        const bool own_mirror =
            label < 0 && label != far_point && is_mirror_of(static_cast<int>(label), k, side);
        if (label >= boundary_label_base || own_mirror || (label < 0 && common_sides != 0))
        {
          // Along a side: a clipped edge, the bisector with the own mirror,
          // or (nucleus on the side) an edge facing a foreign image.
          if (label >= boundary_label_base)
            side = static_cast<Side>(label - boundary_label_base);
          else if (!own_mirror)
            side = static_cast<Side>(__builtin_ctz(common_sides));
          if (!(common_sides & side_bit(side)))
            throw TessellationError("box tessellation: boundary face of nucleus " +
                                    std::to_string(k) + " on the " + side_name(side) +
                                    " side has an end off that side");
          BoundaryFace face;
          face.grain    = k;
          face.side     = side;
          face.vertices = { u, w };
          face.length   = (pw - pu).norm();
          face.height   = box.distance_inside(grain.nucleus, side);
          topology.boundary_faces.push_back(face);
          edge.is_boundary = true;
          edge.index       = topology.n_boundary_faces() - 1;
        }
        else if (label >= 0)
        {
          const unsigned q = static_cast<unsigned>(label);
          auto &c          = edge_channel[next.incoming_edge];
          if (c == invalid_index)
          {
            // First of the two grains: create the channel, oriented
            // from the lower to the higher grain index; grain a walks
            // it from i to j counter-clockwise.
            const bool forward = k < q;
            const unsigned a = forward ? k : q, b = forward ? q : k;
            const Channel channel = make_channel(
                a,
                b,
                nuclei.positions[a],
                nuclei.positions[b],
                forward ? std::array<unsigned, 2>{ u, w } : std::array<unsigned, 2>{ w, u },
                forward ? std::array<Point, 2>{ pu, pw } : std::array<Point, 2>{ pw, pu });
            topology.channels.push_back(channel);
            c = topology.n_channels() - 1;
          }
          else
          {
            const auto &channel = topology.channels[c];
            const bool forward  = channel.grains[0] == k;
            if (channel.grains[forward ? 1 : 0] != q || channel.vertices[forward ? 0 : 1] != u ||
                channel.vertices[forward ? 1 : 0] != w)
              throw TessellationError("box tessellation: grains " + std::to_string(q) + " and " +
                                      std::to_string(k) + " disagree on their channel (vertices " +
                                      std::to_string(u) + ", " + std::to_string(w) + ")");
          }
          edge.index = c;
        }
        else
          throw TessellationError("box tessellation: cell of nucleus " + std::to_string(k) +
                                  " has an edge inside the box facing no grain (vertices " +
                                  std::to_string(u) + ", " + std::to_string(w) + ")");
        grain.edges.push_back(edge);
      }
    }
    count_grains_at_vertices(topology);
    return topology;
  }
} // namespace hottear::micro::internal
