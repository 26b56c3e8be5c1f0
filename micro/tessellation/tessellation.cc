#include <micro/base/exceptions.h>
#include <micro/tessellation/tessellation.h>

#include <algorithm>
#include <numeric>
#include <sstream>

namespace hottear::micro
{
  namespace internal
  {
    void
    check_distinct(const std::vector<Point> &positions, const std::string &origin)
    {
      std::vector<unsigned> order(positions.size());
      std::iota(order.begin(), order.end(), 0u);
      const auto less = [&](const unsigned a, const unsigned b) {
        return positions[a].x() < positions[b].x() ||
               (positions[a].x() == positions[b].x() && positions[a].y() < positions[b].y());
      };
      std::sort(order.begin(), order.end(), less);
      for (std::size_t k = 1; k < order.size(); ++k)
        if (positions[order[k]] == positions[order[k - 1]])
          {
            const unsigned    a = std::min(order[k], order[k - 1]);
            const unsigned    b = std::max(order[k], order[k - 1]);
            std::ostringstream s;
            s.precision(10);
            s << origin << ": nuclei " << a << " and " << b << " coincide at ("
              << positions[a].x() << ", " << positions[a].y()
              << ") m; two grains cannot grow from one point.";
            throw InputError(s.str());
          }
    }
  } // namespace internal

  Topology
  tessellate(const Nuclei &nuclei, const BoundaryKind boundary, const TessellationOptions &options)
  {
    check_nuclei(nuclei, "nuclei");
    if (!(options.edge_tolerance >= 0) || options.edge_tolerance >= 1e-2)
      throw InputError("Edge tolerance = " + std::to_string(options.edge_tolerance) +
                       ": it must lie in [0, 0.01) (fraction of the nucleus spacing).");
    Topology topology = boundary == BoundaryKind::box ?
                          internal::tessellate_box(nuclei, options) :
                          internal::tessellate_periodic(nuclei, options);
    build_elementary_triangles(topology);
    check_topology(topology);
    return topology;
  }
} // namespace hottear::micro
