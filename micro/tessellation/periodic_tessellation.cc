// Periodic Voronoi tessellation with CGAL's Periodic_2_Delaunay_triangulation_2.
//
// The box is a torus: each Delaunay face (in one sheet) is one vertex of the
// cell network, each Delaunay edge one channel. Cells are built in the
// unwrapped frame of their own nucleus; a channel carries the periodic
// shift of its second grain so that geometry never sees the wrap.

#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>
#include <micro/tessellation/union_find.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_2.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_traits_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <sstream>

namespace hottear::micro::internal
{
  namespace
  {
    using Kernel      = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Traits      = CGAL::Periodic_2_Delaunay_triangulation_traits_2<Kernel>;
    using VertexBase0 = CGAL::Periodic_2_triangulation_vertex_base_2<Traits>;
    using VertexBase  = CGAL::Triangulation_vertex_base_with_info_2<unsigned, Traits, VertexBase0>;
    using FaceBase0   = CGAL::Periodic_2_triangulation_face_base_2<Traits>;
    using FaceBase    = CGAL::Triangulation_face_base_with_info_2<int, Traits, FaceBase0>;
    using Tds         = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
    using PeriodicBase = CGAL::Periodic_2_Delaunay_triangulation_2<Traits, Tds>;

    /** Exposes CGAL's dummy points, which keep the triangulation in one sheet while it grows. */
    class Periodic : public PeriodicBase
    {
    public:
      using PeriodicBase::PeriodicBase;
      using PeriodicBase::insert_dummy_points;
    };
    using CgalPoint   = Periodic::Point;

    std::string
    format(const double v)
    {
      std::ostringstream s;
      s.precision(10);
      s << v;
      return s.str();
    }

    /** One corner of a cell in its nucleus' frame, and what lies across the next edge. */
    struct Corner
    {
      int      face_class;
      Point    position;    // in the nucleus' unwrapped frame
      unsigned across;      // neighbouring nucleus across the edge leaving this corner
      Point    across_shift; // its periodic shift relative to this nucleus, metres
    };
  } // namespace

  Topology
  tessellate_periodic(const Nuclei &nuclei, const TessellationOptions &options)
  {
    const Box     &box = nuclei.box;
    const unsigned n   = nuclei.n_nuclei();
    if (box.width != box.height)
      throw InputError("Boundary = periodic needs a square box (the periodic domain of CGAL's "
                       "Periodic_2_Delaunay_triangulation_2): Box width = " +
                       format(box.width) + " m, Box height = " + format(box.height) + " m.");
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
    check_distinct(wrapped, "nuclei (periodic images identified)");

    const double spacing = std::sqrt(box.area() / n);
    const double tol     = options.edge_tolerance * spacing;

    Periodic triangulation(Periodic::Iso_rectangle(0, 0, box.width, box.height));
    {
      std::vector<std::pair<CgalPoint, unsigned>> points;
      points.reserve(n);
      for (unsigned k = 0; k < n; ++k)
        points.emplace_back(CgalPoint(wrapped[k].x(), wrapped[k].y()), k);
      // As CGAL's range insertion does, start from its dummy points so that
      // the triangulation stays in one sheet while it grows (inserting into
      // the 9-sheeted covering is 20x slower), but insert in a fixed Hilbert
      // order and remove the dummies in a fixed order: CGAL shuffles with a
      // global random generator and removes them in address order.
      using SortTraits = CGAL::Spatial_sort_traits_adapter_2<
        Kernel, CGAL::First_of_pair_property_map<std::pair<CgalPoint, unsigned>>>;
      CGAL::hilbert_sort(points.begin(), points.end(), SortTraits());
      std::vector<Periodic::Vertex_handle> dummies = triangulation.insert_dummy_points();
      Periodic::Vertex_handle hint = dummies.front();
      for (const auto &[point, info] : points)
        {
          const auto n_before = triangulation.number_of_vertices();
          hint                = triangulation.insert(point, hint->face());
          if (triangulation.number_of_vertices() == n_before)
            {
              // The point was there: a dummy (the nucleus takes its vertex and
              // the vertex stays), or an earlier nucleus (check_distinct
              // rules that out; guard anyway).
              const auto dummy = std::find(dummies.begin(), dummies.end(), hint);
              if (dummy == dummies.end())
                throw TessellationError("periodic tessellation: nuclei " +
                                        std::to_string(hint->info()) + " and " +
                                        std::to_string(info) + " fall on the same periodic point");
              dummies.erase(dummy);
            }
          hint->info() = info;
        }
      for (const auto &d : dummies)
        triangulation.remove(d);
    }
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
    const auto  shift_of = [&](const Periodic::Offset &o) {
      return Point(o.x() * period.x(), o.y() * period.y());
    };

    int n_faces = 0;
    for (auto f = triangulation.faces_begin(); f != triangulation.faces_end(); ++f)
      f->info() = n_faces++;

    std::vector<Periodic::Vertex_handle> handles(n);
    for (auto v = triangulation.vertices_begin(); v != triangulation.vertices_end(); ++v)
      handles[v->info()] = v;

    // Cell rings in each nucleus' frame.
    std::vector<std::vector<Corner>> rings(n);
    for (unsigned k = 0; k < n; ++k)
      {
        const auto v = handles[k];
        auto       f = triangulation.incident_faces(v), done = f;
        do
          {
            const auto  periodic_triangle = triangulation.periodic_triangle(f);
            const auto  triangle          = triangulation.triangle(periodic_triangle);
            const int   i                 = f->index(v);
            const Point own_shift         = shift_of(periodic_triangle[i].second);
            const auto  c                 = CGAL::circumcenter(triangle);
            const int   j                 = Periodic::cw(i);
            Corner      corner;
            corner.face_class   = f->info();
            corner.position     = Point(c.x(), c.y()) - own_shift;
            corner.across       = f->vertex(j)->info();
            corner.across_shift = shift_of(periodic_triangle[j].second) - own_shift;
            rings[k].push_back(corner);
          }
        while (++f != done);
      }

    // Faces whose circumcentres coincide (co-circular nuclei) or lie within
    // the edge tolerance form one vertex.
    UnionFind classes(n_faces);
    for (const auto &ring : rings)
      for (std::size_t j = 0; j < ring.size(); ++j)
        {
          const auto &a = ring[j], &b = ring[(j + 1) % ring.size()];
          if ((a.position - b.position).norm() <= tol)
            classes.unite(a.face_class, b.face_class);
        }

    Topology topology;
    topology.box      = box;
    topology.boundary = BoundaryKind::periodic;
    std::vector<unsigned> class_vertex(n_faces, invalid_index);
    topology.grains.resize(n);
    // (neighbour, shift, channel) per grain, to find the channel from the other side.
    struct Link
    {
      unsigned neighbour;
      Point    shift;
      unsigned channel;
    };
    std::vector<std::vector<Link>> links(n);
    struct PendingEdge
    {
      unsigned grain, edge, neighbour;
      Point    shift;
      unsigned u, w;
    };
    std::vector<PendingEdge> pending;

    for (unsigned k = 0; k < n; ++k)
      {
        auto &ring = rings[k];
        for (auto &corner : ring)
          corner.face_class = static_cast<int>(classes.find(corner.face_class));
        const auto size  = static_cast<unsigned>(ring.size());
        unsigned   start = 0;
        while (start < size &&
               ring[start].face_class == ring[(start + size - 1) % size].face_class)
          ++start;
        // Runs of one class: the edge that leaves a run is the one leaving its last corner.
        std::vector<unsigned> first_of_run, last_of_run;
        for (unsigned step = 0; step < size && start < size; ++step)
          {
            const unsigned j = (start + step) % size;
            if (first_of_run.empty() || ring[j].face_class != ring[last_of_run.back()].face_class)
              {
                first_of_run.push_back(j);
                last_of_run.push_back(j);
              }
            else
              last_of_run.back() = j;
          }
        if (first_of_run.size() < 3)
          throw TessellationError("periodic tessellation: cell of nucleus " + std::to_string(k) +
                                  " collapsed to " + std::to_string(first_of_run.size()) +
                                  " corners (edge tolerance too large?)");

        Grain &grain      = topology.grains[k];
        grain.nucleus     = wrapped[k];
        grain.position    = wrapped[k];
        grain.orientation = nuclei.orientations[k];
        for (const unsigned j : first_of_run)
          {
            const Corner &corner = ring[j];
            auto         &vertex = class_vertex[corner.face_class];
            if (vertex == invalid_index)
              {
                Vertex created;
                Point  p = corner.position;
                p.x() -= std::floor(p.x() / box.width) * box.width;
                p.y() -= std::floor(p.y() / box.height) * box.height;
                if (p.x() >= box.width)
                  p.x() = 0;
                if (p.y() >= box.height)
                  p.y() = 0;
                created.position = p;
                topology.vertices.push_back(created);
                vertex = topology.n_vertices() - 1;
              }
            grain.vertices.push_back(vertex);
            grain.corners.push_back(corner.position);
          }

        const auto m = static_cast<unsigned>(first_of_run.size());
        for (unsigned e = 0; e < m; ++e)
          {
            const Corner  &leaving = ring[last_of_run[e]];
            const unsigned q       = leaving.across;
            const Point    shift   = leaving.across_shift;
            const unsigned u = grain.vertices[e], w = grain.vertices[(e + 1) % m];
            Grain::Edge    edge;
            // The channel is created by the grain with the smaller index (for
            // a nucleus facing its own image: by the edge whose shift is
            // lexicographically positive).
            const bool owner =
              k < q ||
              (k == q && (shift.x() > 0 || (shift.x() == 0 && shift.y() > 0)));
            if (owner)
              {
                Channel channel;
                channel.grains     = {k, q};
                const Point d      = wrapped[q] + shift - wrapped[k];
                channel.normal     = d.normalized();
                channel.tangent    = Point(-channel.normal.y(), channel.normal.x());
                channel.height     = 0.5 * d.norm();
                channel.vertices   = {u, w};
                channel.end_points = {grain.corners[e], grain.corners[(e + 1) % m]};
                channel.length     = (channel.end_points[1] - channel.end_points[0]).norm();
                channel.offset     = shift;
                topology.channels.push_back(channel);
                edge.index = topology.n_channels() - 1;
                links[k].push_back({q, shift, edge.index});
              }
            else
              pending.push_back({k, e, q, shift, u, w});
            grain.edges.push_back(edge);
          }
      }
    // Edges of the second grain of each channel, now that every channel exists.
    for (const auto &[k, e, q, shift, u, w] : pending)
      {
        Grain::Edge &edge = topology.grains[k].edges[e];
              {
                for (const auto &link : links[q])
                  if (link.neighbour == k && (link.shift + shift).norm() <= 1e-9 * box.width)
                    edge.index = link.channel;
                if (edge.index == invalid_index)
                  throw TessellationError("periodic tessellation: grain " + std::to_string(k) +
                                          " sees a channel to grain " + std::to_string(q) +
                                          " that grain " + std::to_string(q) + " does not");
                const auto &channel = topology.channels[edge.index];
                if (channel.vertices[0] != w || channel.vertices[1] != u)
                if (channel.vertices[0] != w || channel.vertices[1] != u)
                  throw TessellationError("periodic tessellation: grains " + std::to_string(q) +
                                          " and " + std::to_string(k) +
                                          " disagree on the end vertices of their channel");
              }
      }
    for (const auto &grain : topology.grains)
      for (const unsigned v : grain.vertices)
        ++topology.vertices[v].n_grains;
    return topology;
  }
} // namespace hottear::micro::internal
