#pragma once

#include <micro/base/box.h>

#include <array>
#include <vector>

namespace hottear::micro
{
  /** Marker for "no such index". */
  constexpr unsigned invalid_index = static_cast<unsigned>(-1);

  /** One grain: a Voronoi cell around its nucleus. */
  struct Grain
  {
    /** Nucleus (the cell's generator), metres. */
    Point nucleus;
    /** Current position of the grain's reference point (the nucleus until grains move), metres. */
    Point position;
    /** Crystal orientation theta in [0, pi/3), radians. */
    double orientation = 0;
    /** Cell corners, counter-clockwise, as indices into Topology::vertices. */
    std::vector<unsigned> vertices;
    /**
     * Cell corners in this grain's own unwrapped frame (for periodic RVEs a
     * corner can lie outside the box; Topology::vertices holds it wrapped).
     */
    std::vector<Point> corners;
    /**
     * Edges of the cell, counter-clockwise; edge k joins corners k and k+1.
     * Each is a channel (is_boundary = false) or a boundary face.
     */
    struct Edge
    {
      bool is_boundary = false;
      unsigned index   = invalid_index;
    };
    std::vector<Edge> edges;
  };

  /** A cell corner: a triple (or multiple) junction, a pressure node. */
  struct Vertex
  {
    /** Position in the box, metres (wrapped into the box for periodic RVEs). */
    Point position;
    /** Bits side_bit(Side) of the box sides it lies on (0 inside, 2 bits at a corner). */
    unsigned sides = 0;
    /** Number of grains meeting here (3 for a triple junction; 4+ at co-circular nuclei). */
    unsigned n_grains = 0;
  };

  /**
   * A Voronoi edge between two grains a < b: a liquid channel (or later a
   * solid bridge). Local frame: n from a to b, t from vertex i to vertex j,
   * chosen so that (n, t) is right-handed.
   */
  struct Channel
  {
    /** Grains a < b (a == b only for a nucleus facing its own periodic image). */
    std::array<unsigned, 2> grains = { { invalid_index, invalid_index } };
    /** End vertices i and j; grain a walks its cell from i to j. */
    std::array<unsigned, 2> vertices = { { invalid_index, invalid_index } };
    /** Edge length L_tot, metres. */
    double length = 0;
    /** Distance H from either nucleus to the edge, metres (half the nucleus distance). */
    double height = 0;
    /** Unit normal from grain a to grain b. */
    Point normal;
    /** Unit tangent from vertex i to vertex j. */
    Point tangent;
    /** End points i and j in grain a's unwrapped frame, metres. */
    std::array<Point, 2> end_points;
    /**
     * Periodic shift of grain b: its nucleus as seen across this channel is
     * nucleus_b + offset (zero for box RVEs and for channels inside the box).
     */
    Point offset = Point::Zero();
  };

  /** A face of a boundary grain lying on a box side. */
  struct BoundaryFace
  {
    /** The boundary grain this face belongs to. */
    unsigned grain = invalid_index;
    /** The box side it lies on. */
    Side side = Side::left;
    /** End vertices, in the grain's counter-clockwise order. */
    std::array<unsigned, 2> vertices = { { invalid_index, invalid_index } };
    /** Face length L_b, metres. */
    double length = 0;
    /** Distance from the grain's nucleus to the side, metres. */
    double height = 0;
  };

  /**
   * Elementary triangle: a nucleus and one edge of its cell. Channels have
   * two mirror triangles (one per grain), boundary faces one.
   */
  struct ElementaryTriangle
  {
    unsigned grain = invalid_index;
    /** Channel or boundary face index, per is_boundary. */
    unsigned edge    = invalid_index;
    bool is_boundary = false;
  };

  /**
   * The grain network of an RVE: the Voronoi tessellation of its nuclei
   * with the adjacency the mechanics needs. Built by tessellate(); holds
   * geometry only (no solid fraction: see SolidState).
   */
  struct Topology
  {
    /** The RVE rectangle. */
    Box box;
    /** How its sides are closed. */
    BoundaryKind boundary = BoundaryKind::box;
    /** One per nucleus, in the nuclei's order. */
    std::vector<Grain> grains;
    /** Cell corners (pressure nodes). */
    std::vector<Vertex> vertices;
    /** Voronoi edges between two grains. */
    std::vector<Channel> channels;
    /** Cell edges on the box sides (none for periodic RVEs). */
    std::vector<BoundaryFace> boundary_faces;
    /** Nucleus + edge triangles, grain by grain in cell order. */
    std::vector<ElementaryTriangle> triangles;

    unsigned
    n_grains() const
    {
      return static_cast<unsigned>(grains.size());
    }
    unsigned
    n_vertices() const
    {
      return static_cast<unsigned>(vertices.size());
    }
    unsigned
    n_channels() const
    {
      return static_cast<unsigned>(channels.size());
    }
    unsigned
    n_boundary_faces() const
    {
      return static_cast<unsigned>(boundary_faces.size());
    }
  };

  /** Height H of triangle @p t: distance from its nucleus to its edge, metres. */
  double
  triangle_height(const Topology &topology, const ElementaryTriangle &t);

  /** Area H L_tot / 2 of triangle @p t, m^2. */
  double
  triangle_area(const Topology &topology, const ElementaryTriangle &t);

  /** Area of grain @p g's cell (shoelace on its corners), m^2. */
  double
  cell_area(const Topology &topology, unsigned g);

  /**
   * V - E + F of the cell graph, counting the outer face for box RVEs
   * (expected 2) and none for periodic ones (a torus: expected 0). Edges
   * are channels plus boundary faces.
   */
  int
  euler_characteristic(const Topology &topology);

  /**
   * The channel between grains @p a and @p b whose nucleus, seen from a
   * across the channel, is at @p nucleus_b (= its position + @p offset).
   * @p vertices and @p end_points (in a's frame) run from i to j, the way
   * grain a walks its cell counter-clockwise.
   */
  Channel
  make_channel(unsigned a,
               unsigned b,
               const Point &nucleus_a,
               const Point &nucleus_b,
               const std::array<unsigned, 2> &vertices,
               const std::array<Point, 2> &end_points,
               const Point &offset = Point::Zero());

  /** Sets Vertex::n_grains from the grains' corner lists. */
  void
  count_grains_at_vertices(Topology &topology);

  /**
   * Fills Topology::triangles from the grains' edges. Called by the
   * tessellation; public for callers that build a topology by hand.
   */
  void
  build_elementary_triangles(Topology &topology);

  /**
   * Checks the invariants of a topology and throws TessellationError naming
   * the first grain, channel or vertex that breaks one: indices in range;
   * every channel listed by exactly its two grains, walked i -> j by grain a
   * and j -> i by grain b; every boundary face listed by its own grain;
   * every cell corner at its vertex (up to whole periods); positive lengths
   * and counter-clockwise cells of positive area.
   */
  void
  check_topology(const Topology &topology);
} // namespace hottear::micro
