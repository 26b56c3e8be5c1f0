#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>

#include <micro/base/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hottear::micro
{
  namespace internal
  {
    void
    check_distinct(const std::vector<Point> &positions,
                   const double tolerance,
                   const std::string &origin)
    {
      std::vector<unsigned> order(positions.size());
      std::iota(order.begin(), order.end(), 0u);
      std::sort(order.begin(),
                order.end(),
                [&](const unsigned a, const unsigned b)
                {
                  return positions[a].x() < positions[b].x() ||
                         (positions[a].x() == positions[b].x() &&
                          positions[a].y() < positions[b].y());
                });
      // Sweep in x: only nuclei within the tolerance in x can be too close.
      for (std::size_t k = 0; k < order.size(); ++k)
        for (std::size_t l = k + 1;
             l < order.size() && positions[order[l]].x() - positions[order[k]].x() <= tolerance;
             ++l)
        {
          const Point &p = positions[order[k]], &q = positions[order[l]];
          if (std::abs(p.y() - q.y()) > tolerance)
            continue;
          const unsigned a = std::min(order[k], order[l]);
          const unsigned b = std::max(order[k], order[l]);
          if (p == q)
            throw InputError(origin + ": nuclei " + std::to_string(a) + " and " +
                             std::to_string(b) + " coincide at (" + format_number(p.x()) + ", " +
                             format_number(p.y()) + ") m; two grains cannot grow from one point.");
          throw InputError(origin + ": nuclei " + std::to_string(a) + " and " + std::to_string(b) +
                           " are " + format_number((p - q).norm()) +
                           " m apart, within the rounding tolerance " + format_number(tolerance) +
                           " m of this box; merge them or move one.");
        }
    }
  } // namespace internal

  Topology
  tessellate(const Nuclei &nuclei, const BoundaryKind boundary, const TessellationOptions &options)
  {
    check_nuclei(nuclei, "nuclei");
    if (!(options.edge_tolerance >= 0) || options.edge_tolerance > 1e-2)
      throw InputError("Edge tolerance = " + format_number(options.edge_tolerance) +
                       ": it must lie in [0, 0.01] (fraction of the nucleus spacing).");
    Topology topology = boundary == BoundaryKind::box
                            ? internal::tessellate_box(nuclei, options)
                            : internal::tessellate_periodic(nuclei, options);
    build_elementary_triangles(topology);
    check_topology(topology);
    return topology;
  }
} // namespace hottear::micro
