// Periodic Voronoi tessellation with CGAL's Periodic_2_Delaunay_triangulation_2.
//
// The box is a torus: each Delaunay face (in one sheet) is a vertex of the
// cell network (faces with co-circular nuclei share one), each Delaunay edge
// a channel. Every face gets its circumcentre once, in the frame of its own
// vertex offsets; a cell corner is that vertex's one (wrapped) position
// moved by the period into the unwrapped frame of the cell's nucleus, so
// all cells sharing a vertex agree on it. A channel carries the periodic
// shift of its second grain so that geometry never sees the wrap.

#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/tessellation/tessellation.h>
#include <micro/tessellation/union_find.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_2.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_traits_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace hottear::micro::internal
{
  namespace
  {
    using Kernel       = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Traits       = CGAL::Periodic_2_Delaunay_triangulation_traits_2<Kernel>;
    using VertexBase0  = CGAL::Periodic_2_triangulation_vertex_base_2<Traits>;
    using VertexBase   = CGAL::Triangulation_vertex_base_with_info_2<unsigned, Traits, VertexBase0>;
    using FaceBase0    = CGAL::Periodic_2_triangulation_face_base_2<Traits>;
    using FaceBase     = CGAL::Triangulation_face_base_with_info_2<int, Traits, FaceBase0>;
    using Tds          = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
    using PeriodicBase = CGAL::Periodic_2_Delaunay_triangulation_2<Traits, Tds>;
    using Offset       = PeriodicBase::Offset;

    /** Exposes CGAL's dummy points, which keep the triangulation in one sheet while it grows. */
    class Periodic : public PeriodicBase
    {
    public:
      using PeriodicBase::insert_dummy_points;
      using PeriodicBase::PeriodicBase;
    };
    using CgalPoint = Periodic::Point;

    /**
     * Inserts the nuclei. As CGAL's range insertion does, it starts from
     * CGAL's dummy points so that the triangulation stays in one sheet while
     * it grows (inserting into the 9-sheeted covering is 20x slower), but it
     * inserts in a fixed Hilbert order and removes the dummies in a fixed
     * order: CGAL shuffles with a global random generator and removes them
     * in address order, which would make results differ from run to run.
     */
    void
    insert_nuclei(Periodic &triangulation, const std::vector<Point> &positions)
    {
      std::vector<std::pair<CgalPoint, unsigned>> points;
      points.reserve(positions.size());
      for (unsigned k = 0; k < positions.size(); ++k)
        points.emplace_back(CgalPoint(positions[k].x(), positions[k].y()), k);
      using SortTraits = CGAL::Spatial_sort_traits_adapter_2<
          Kernel,
          CGAL::First_of_pair_property_map<std::pair<CgalPoint, unsigned>>>;
      CGAL::hilbert_sort(points.begin(), points.end(), SortTraits());

      std::vector<Periodic::Vertex_handle> dummies = triangulation.insert_dummy_points();
      Periodic::Vertex_handle hint                 = dummies.front();
      for (const auto &[point, info] : points)
      {
        const auto n_before = triangulation.number_of_vertices();
        hint                = triangulation.insert(point, hint->face());
        if (triangulation.number_of_vertices() == n_before)
        {
          // The point was there: a dummy, whose vertex the nucleus takes
          // over (it then stays), or an earlier nucleus (ruled out by
          // check_distinct; guarded anyway).
          const auto dummy = std::find(dummies.begin(), dummies.end(), hint);
          if (dummy == dummies.end())
            throw TessellationError("periodic tessellation: nuclei " +
                                    std::to_string(hint->info()) + " and " + std::to_string(info) +
                                    " fall on the same periodic point");
          dummies.erase(dummy);
        }
        hint->info() = info;
      }
      for (const auto &d : dummies)
        triangulation.remove(d);
    }

    /** Circumcentre of a face and the offsets of its vertices, in one frame. */
    struct FaceGeometry
    {
      Point centre;
      std::array<Offset, 3> offsets;
    };
  } // namespace

  Topology
  tessellate_periodic(const Nuclei &nuclei, const TessellationOptions &options)
  {
    const Box &box   = nuclei.box;
    const unsigned n = nuclei.n_nuclei();
    if (box.width != box.height)
      throw InputError("Boundary = periodic needs a square box (the periodic domain of CGAL's "
                       "Periodic_2_Delaunay_triangulation_2): Box width = " +
                       format_number(box.width) + " m, Box height = " + format_number(box.height) +
                       " m.");
    // The periodic domain is half-open: a nucleus on the right or top side
    // is the same point as its image on the left or bottom side.
    std::vector<Point> wrapped(nuclei.positions);
    for (auto &p : wrapped)
    {
      if (p.x() >= box.width)
        p.x() -= box.width;
      if (p.y() >= box.height)
        p.y() -= box.height;
    }
    const double spacing = std::sqrt(box.area() / n);
    check_distinct(wrapped,
                   64 * std::numeric_limits<double>::epsilon() * box.width,
                   "nuclei (periodic images identified)");
    const double tol = options.edge_tolerance * spacing;

    Periodic triangulation(Periodic::Iso_rectangle(0, 0, box.width, box.height));
    insert_nuclei(triangulation, wrapped);
    if (triangulation.number_of_vertices() != n)
      throw TessellationError("periodic tessellation: CGAL holds " +
                              std::to_string(triangulation.number_of_vertices()) + " of " +
                              std::to_string(n) + " nuclei");
    if (!triangulation.is_triangulation_in_1_sheet())
      throw InputError("Boundary = periodic: the Delaunay triangulation of these " +
                       std::to_string(n) +
                       " nuclei is not valid in one sheet of the periodic box (some empty "
                       "circle is too large for the box: too few nuclei, or nuclei clustered); "
                       "use more grains or Boundary = box.");
    // Small point sets are kept in CGAL's 9-sheeted covering even when one
    // sheet is valid: every face would then appear nine times.
    if (!triangulation.is_1_cover())
      triangulation.convert_to_1_sheeted_covering();

    const Point period(box.width, box.height);
    const auto shift_of = [&](const Offset &o)
    { return Point(o.x() * period.x(), o.y() * period.y()); };

    // Every face once: circumcentre and vertex offsets.
    int n_faces = 0;
    for (auto f = triangulation.faces_begin(); f != triangulation.faces_end(); ++f)
      f->info() = n_faces++;
    std::vector<FaceGeometry> faces(n_faces);
    for (auto f = triangulation.faces_begin(); f != triangulation.faces_end(); ++f)
    {
      const auto periodic_triangle = triangulation.periodic_triangle(f);
      const auto c                 = CGAL::circumcenter(triangulation.triangle(periodic_triangle));
      auto &face                   = faces[f->info()];
      face.centre                  = Point(c.x(), c.y());
      for (int i = 0; i < 3; ++i)
        face.offsets[i] = periodic_triangle[i].second;
    }

    // Faces whose circumcentres coincide (co-circular nuclei, asked of the
    // exact predicate with offsets) or lie within the edge tolerance form
    // one vertex; its representative is its smallest face.
    UnionFind classes(n_faces);
    const auto &side_of_circle = triangulation.geom_traits().side_of_oriented_circle_2_object();
    for (auto f = triangulation.faces_begin(); f != triangulation.faces_end(); ++f)
      for (int e = 0; e < 3; ++e)
      {
        const auto g = f->neighbor(e);
        if (g->info() < f->info())
          continue; // each edge once
        // Bring g into f's frame through a vertex they share.
        const auto shared     = f->vertex(Periodic::ccw(e));
        const FaceGeometry &a = faces[f->info()], &b = faces[g->info()];
        const Offset to_f = a.offsets[f->index(shared)] - b.offsets[g->index(shared)];
        const double gap  = (b.centre + shift_of(to_f) - a.centre).norm();
        bool merge        = gap <= tol;
        if (!merge && gap <= 1e-6 * spacing)
        {
          const int opposite = g->index(f);
          merge              = side_of_circle(f->vertex(0)->point(),
                                 f->vertex(1)->point(),
                                 f->vertex(2)->point(),
                                 g->vertex(opposite)->point(),
                                 a.offsets[0],
                                 a.offsets[1],
                                 a.offsets[2],
                                 b.offsets[opposite] + to_f) == CGAL::ON_ORIENTED_BOUNDARY;
        }
        if (merge)
          classes.unite(f->info(), g->info());
      }

    Topology topology;
    topology.box      = box;
    topology.boundary = BoundaryKind::periodic;
    topology.grains.resize(n);
    topology.channels.reserve(3 * static_cast<std::size_t>(n));
    std::vector<unsigned> class_vertex(n_faces, invalid_index);
    // Channels are found from their second grain through their Delaunay
    // edge, named 3 f + e by the smaller of its two faces.
    std::vector<unsigned> edge_channel(3 * static_cast<std::size_t>(n_faces), invalid_index);

    std::vector<Periodic::Vertex_handle> handles(n);
    for (auto v = triangulation.vertices_begin(); v != triangulation.vertices_end(); ++v)
      handles[v->info()] = v;

    /** One corner of a cell: its class, its position in the nucleus' frame, the edge leaving it. */
    struct Corner
    {
      unsigned face_class;
      Point position;
      unsigned across;    // nucleus across the edge leaving this corner
      Point across_shift; // its periodic shift relative to this nucleus, metres
      unsigned edge;      // Delaunay edge of that Voronoi edge
    };
    std::vector<Corner> ring, runs;
    for (unsigned k = 0; k < n; ++k)
    {
      const auto v = handles[k];
      auto f = triangulation.incident_faces(v), done = f;
      ring.clear();
      do
      {
        const FaceGeometry &face = faces[f->info()];
        const int i              = f->index(v);
        const int j              = Periodic::cw(i);
        const Point own          = shift_of(face.offsets[i]);
        // The edge leaving this corner is dual to the Delaunay edge (v,
        // vertex cw(i)), opposite vertex ccw(i).
        const int e  = Periodic::ccw(i);
        const auto g = f->neighbor(e);
        Corner corner;
        corner.face_class   = classes.find(f->info());
        corner.position     = face.centre - own;
        corner.across       = f->vertex(j)->info();
        corner.across_shift = shift_of(face.offsets[j]) - own;
        corner.edge         = std::min(3 * static_cast<unsigned>(f->info()) + e,
                               3 * static_cast<unsigned>(g->info()) + g->index(f));
        ring.push_back(corner);
      } while (++f != done);

      // Runs of one class are one corner; the edge leaving a run is the
      // one leaving its last face. Start where a run begins.
      const auto size = static_cast<unsigned>(ring.size());
      unsigned start  = 0;
      while (start < size && ring[start].face_class == ring[(start + size - 1) % size].face_class)
        ++start;
      runs.clear();
      for (unsigned step = 0; step < size && start < size; ++step)
      {
        const Corner &c = ring[(start + step) % size];
        if (runs.empty() || runs.back().face_class != c.face_class)
          runs.push_back(c);
        else
        {
          runs.back().across       = c.across;
          runs.back().across_shift = c.across_shift;
          runs.back().edge         = c.edge;
        }
      }
      if (runs.size() < 3)
        throw TessellationError("periodic tessellation: cell of nucleus " + std::to_string(k) +
                                " collapsed to " + std::to_string(runs.size()) +
                                " corners (edge tolerance too large?)");

      Grain &grain      = topology.grains[k];
      grain.nucleus     = wrapped[k];
      grain.position    = wrapped[k];
      grain.orientation = nuclei.orientations[k];
      grain.vertices.reserve(runs.size());
      grain.corners.reserve(runs.size());
      grain.edges.reserve(runs.size());
      for (const Corner &c : runs)
      {
        auto &vertex = class_vertex[c.face_class];
        if (vertex == invalid_index)
        {
          // The class position, wrapped into [0, L) x [0, L).
          Point p = faces[c.face_class].centre;
          p.x() -= std::floor(p.x() / box.width) * box.width;
          p.y() -= std::floor(p.y() / box.height) * box.height;
          if (p.x() >= box.width)
            p.x() = 0;
          if (p.y() >= box.height)
            p.y() = 0;
          Vertex created;
          created.position = p;
          topology.vertices.push_back(created);
          vertex = topology.n_vertices() - 1;
        }
        // The vertex's one position, moved by whole periods to this cell.
        const Point &p = topology.vertices[vertex].position;
        const Point d  = c.position - p;
        grain.vertices.push_back(vertex);
        grain.corners.push_back(p + Point(std::round(d.x() / box.width) * box.width,
                                          std::round(d.y() / box.height) * box.height));
      }

      const auto m = static_cast<unsigned>(runs.size());
      for (unsigned e = 0; e < m; ++e)
      {
        const Corner &leaving = runs[e];
        const unsigned q      = leaving.across;
        const unsigned u = grain.vertices[e], w = grain.vertices[(e + 1) % m];
        Grain::Edge edge;
        auto &c = edge_channel[leaving.edge];
        if (c == invalid_index)
        {
          // First of the two grains: the channel runs from the lower to
          // the higher index (for a nucleus facing its own image, from
          // this side); grain a walks it from i to j counter-clockwise.
          const bool forward = k <= q;
          const Point shift  = forward ? leaving.across_shift : Point(-leaving.across_shift);
          const unsigned a = forward ? k : q, b = forward ? q : k;
          const Point pu = grain.corners[e], pw = grain.corners[(e + 1) % m];
          // End points in grain a's frame.
          const Channel channel = make_channel(
              a,
              b,
              wrapped[a],
              wrapped[b] + shift,
              forward ? std::array<unsigned, 2>{ u, w } : std::array<unsigned, 2>{ w, u },
              forward ? std::array<Point, 2>{ pu, pw }
                      : std::array<Point, 2>{ Point(pw + shift), Point(pu + shift) },
              shift);
          topology.channels.push_back(channel);
          c = topology.n_channels() - 1;
        }
        else
        {
          const auto &channel = topology.channels[c];
          const bool forward  = channel.grains[0] == k &&
                               (channel.grains[1] != k ||
                                (leaving.across_shift - channel.offset).norm() < 1e-9 * box.width);
          if (channel.grains[forward ? 1 : 0] != q || channel.vertices[forward ? 0 : 1] != u ||
              channel.vertices[forward ? 1 : 0] != w)
            throw TessellationError("periodic tessellation: grains " + std::to_string(q) + " and " +
                                    std::to_string(k) + " disagree on their channel (vertices " +
                                    std::to_string(u) + ", " + std::to_string(w) + ")");
        }
        edge.index = c;
        grain.edges.push_back(edge);
      }
    }
    count_grains_at_vertices(topology);
    return topology;
  }
} // namespace hottear::micro::internal
