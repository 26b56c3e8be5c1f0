#include <micro/base/exceptions.h>
#include <micro/mechanics/network_system.h>
#include <micro/mechanics/side_components.h>
#include <micro/tessellation/union_find.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /**
     * Rotation of a channel's local unknowns (P_i, P_j, V_a^n, V_b^n, V_a^t,
     * V_b^t) from the global ones (P_i, P_j, V_aX, V_aY, V_bX, V_bY).
     */
    Eigen::Matrix<double, 6, 6>
    local_from_global(const Channel &c)
    {
      Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Zero();
      T(0, 0)                       = 1;
      T(1, 1)                       = 1;
      T(2, 2)                       = c.normal.x();
      T(2, 3)                       = c.normal.y();
      T(3, 4)                       = c.normal.x();
      T(3, 5)                       = c.normal.y();
      T(4, 2)                       = c.tangent.x();
      T(4, 3)                       = c.tangent.y();
      T(5, 4)                       = c.tangent.x();
      T(5, 5)                       = c.tangent.y();
      return T;
    }

    /**
     * K = T^T E T for the rotation T of local_from_global(), exploiting its
     * structure (two 2x2 rotations): about 100 flops instead of 864.
     */
    void
    rotate_to_global(const Channel &c,
                     const Eigen::Matrix<double, 6, 6> &E,
                     Eigen::Matrix<double, 6, 6> &K)
    {
      const double nx = c.normal.x(), ny = c.normal.y(), tx = c.tangent.x(), ty = c.tangent.y();
      // M = E T: global columns from the local ones.
      Eigen::Matrix<double, 6, 6> M;
      M.col(0) = E.col(0);
      M.col(1) = E.col(1);
      M.col(2) = nx * E.col(2) + tx * E.col(4);
      M.col(3) = ny * E.col(2) + ty * E.col(4);
      M.col(4) = nx * E.col(3) + tx * E.col(5);
      M.col(5) = ny * E.col(3) + ty * E.col(5);
      // K = T^T M: global rows from the local ones.
      K.row(0) = M.row(0);
      K.row(1) = M.row(1);
      K.row(2) = nx * M.row(2) + tx * M.row(4);
      K.row(3) = ny * M.row(2) + ty * M.row(4);
      K.row(4) = nx * M.row(3) + tx * M.row(5);
      K.row(5) = ny * M.row(3) + ty * M.row(5);
    }

    std::string
    grain_label(const Clusters &clusters, const unsigned cluster)
    {
      std::ostringstream s;
      s << "grain " << clusters.first_grain[cluster];
      if (clusters.size[cluster] > 1)
        s << " (cluster of " << clusters.size[cluster] << " grains)";
      return s.str();
    }
  } // namespace

  double
  cavitation_pressure(const MechanicsParameters &parameters, const double h)
  {
    return parameters.pore_gas_pressure - parameters.impregnation_factor / h;
  }

  NetworkState
  reference_state(const Topology &topology)
  {
    NetworkState state;
    state.displacement.assign(topology.n_grains(), Point::Zero());
    state.bridged.assign(topology.n_channels(), 0);
    return state;
  }

  ChannelGeometry
  channel_geometry(const Topology &topology,
                   const SolidState &solid,
                   const SolidFaces &faces,
                   const NetworkState &state,
                   const unsigned channel)
  {
    const Channel &c = topology.channels[channel];
    const double g   = solid.channel_solid_fraction[channel];
    ChannelGeometry geometry;
    geometry.relative_displacement = state.displacement[c.grains[1]] -
                                     state.displacement[c.grains[0]] +
                                     state.displacement_gradient * c.offset;
    geometry.h       = half_width(c.height, g) + 0.5 * geometry.relative_displacement.dot(c.normal);
    geometry.overlap = channel_overlap(faces.channel[channel][0],
                                       faces.channel[channel][1],
                                       geometry.relative_displacement.dot(c.tangent));
    // Both faces vanished (strongly non-uniform g): the minimum overlap of
    // the L_c -> 0 rule is taken from the edge instead.
    if (geometry.overlap.L <= 0)
      geometry.overlap.L = c.length;
    // Beyond a slip of the faces' own lengths (L_c = 0) the centred lever
    // lengths turn negative. They are not clamped: L_ja - L_jb = -Delta_t is
    // what closes the contour around each vertex (and makes the junction
    // frame invariant); clamped, a uniform velocity changed the pressures
    // (docs/theory.md). The tension test flags such faces instead
    // (faces_slid_past(): the trigger of a neighbour revision).
    return geometry;
  }

  Clusters
  find_clusters(const Topology &topology, const NetworkState &state)
  {
    UnionFind sets(topology.n_grains());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (state.bridged[c])
        sets.unite(topology.channels[c].grains[0], topology.channels[c].grains[1]);
    Clusters clusters;
    clusters.cluster_of.assign(topology.n_grains(), invalid_index);
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const unsigned root = sets.find(g);
      if (root == g)
      {
        clusters.cluster_of[g] = clusters.n_clusters();
        clusters.first_grain.push_back(g);
        clusters.size.push_back(0);
      }
      // The root is the smallest grain of the set, so it was numbered first.
      clusters.cluster_of[g] = clusters.cluster_of[root];
      ++clusters.size[clusters.cluster_of[g]];
    }
    return clusters;
  }

  NetworkSystem::NetworkSystem(const Topology &topology,
                               const SolidState &solid,
                               const MechanicsParameters &parameters)
      : topo(topology), solid(solid), parameters(parameters), solver(parameters.solver)
  {
    if (solid.channel_solid_fraction.size() != topology.n_channels() ||
        solid.face_solid_fraction.size() != topology.n_boundary_faces())
      throw std::invalid_argument(
          "NetworkSystem: the solid state does not belong to this topology");
    solid_faces_ = solid_faces(topology, solid);
    // Start the backend (MPI for MUMPS) before any large buffer is written.
    solver.prepare(topology.n_vertices() + 2 * topology.n_grains());
  }

  void
  NetworkSystem::set_solid_state(const SolidState &new_solid)
  {
    if (new_solid.channel_solid_fraction.size() != topo.n_channels() ||
        new_solid.face_solid_fraction.size() != topo.n_boundary_faces())
      throw std::invalid_argument(
          "NetworkSystem: the solid state does not belong to this topology");
    solid        = new_solid;
    solid_faces_ = solid_faces(topo, solid);
    // The boundary films, the liquid vertices and the sealed pockets follow
    // from the solid (a face reaching g = 1 carries no film any more): the
    // next solve rebuilds the layout.
    layout_stale = true;
  }

  const SolverStatistics &
  NetworkSystem::solver_statistics() const
  {
    return solver.statistics();
  }

  void
  NetworkSystem::build_layout(const NetworkState &state, const BoundaryConditions &conditions)
  {
    const unsigned n_vertices = topo.n_vertices();
    const bool periodic       = topo.boundary == BoundaryKind::periodic;
    if (periodic && !conditions.fix_all_grains && !conditions.macro.active)
      throw MechanicsError(
          "moving grains in a periodic RVE need a macroscopic load (BoundaryConditions::macro): "
          "without it periodic RVEs support fixed grains (permeability) only");

    clusters                  = find_clusters(topo, state);
    bridged_in_layout         = state.bridged;
    pores_in_layout           = state.pore;
    layout_fix_all_grains     = conditions.fix_all_grains;
    const unsigned n_clusters = clusters.n_clusters();
    const unsigned n_extended = n_vertices + 2 * n_clusters;

    // Liquid channels and pressure nodes.
    liquid_channels.clear();
    pore_channels.clear();
    is_liquid_vertex.assign(n_vertices, 0);
    for (unsigned c = 0; c < topo.n_channels(); ++c)
      if (!state.bridged[c] && is_pore(state, c))
        pore_channels.push_back(c);
      else if (!state.bridged[c])
      {
        liquid_channels.push_back(c);
        for (const unsigned v : topo.channels[c].vertices)
          is_liquid_vertex[v] = 1;
      }

    // Films between boundary grains and a side their normal motion is tied
    // to (a symmetry plane moving with them) keep their width: half channels.
    boundary_films.clear();
    if (!periodic)
      for (unsigned f = 0; f < topo.n_boundary_faces(); ++f)
      {
        const BoundaryFace &face = topo.boundary_faces[f];
        if ((conditions.fix_all_grains || conditions[face.side].fix_velocity) &&
            half_width(face.height, solid.face_solid_fraction[f]) > 0 &&
            solid_faces_.boundary_length[f] > 0)
        {
          boundary_films.push_back(f);
          for (const unsigned v : face.vertices)
            is_liquid_vertex[v] = 1;
        }
      }
    face_has_film.assign(topo.n_boundary_faces(), 0);
    for (const unsigned f : boundary_films)
      face_has_film[f] = 1;

    // In the junction frame a bridge's end sections are solid sides of the
    // vertex regions: their motion changes the regions' area and the
    // regions' pressure pushes them (docs/theory.md section 6).
    const bool junctions =
        parameters.flux_frame == FluxFrame::junctions && !conditions.fix_all_grains;
    element_channels = liquid_channels;
    if (junctions)
      for (unsigned c = 0; c < topo.n_channels(); ++c)
        if (state.bridged[c] && (is_liquid_vertex[topo.channels[c].vertices[0]] ||
                                 is_liquid_vertex[topo.channels[c].vertices[1]]))
          element_channels.push_back(c);

    // Imposed unknowns: pressures on fed sides, grain velocities on constrained sides.
    is_imposed.assign(n_extended, 0);
    imposing_side.assign(n_extended, -1);
    std::vector<double> imposed_value(n_extended, 0);
    if (!periodic)
      for (unsigned v = 0; v < n_vertices; ++v)
        for (const Side s : all_sides)
          if ((topo.vertices[v].sides & side_bit(s)) && conditions[s].fix_pressure &&
              is_liquid_vertex[v])
          {
            if (is_imposed[v] && imposed_value[v] != conditions[s].pressure)
            {
              std::ostringstream m;
              m << "vertex " << v << " lies on two sides with different imposed pressures ("
                << imposed_value[v] << " Pa and " << conditions[s].pressure << " Pa on the "
                << side_name(s) << " side)";
              throw InputError(m.str());
            }
            is_imposed[v]    = 1;
            imposed_value[v] = conditions[s].pressure;
          }
    // Vertices a pore touches are held at its pressure (a fed side's
    // pressure, the reservoir, takes precedence).
    is_pore_vertex.assign(n_vertices, 0);
    for (const unsigned c : pore_channels)
      for (const unsigned v : topo.channels[c].vertices)
        if (is_liquid_vertex[v] && !is_imposed[v])
        {
          is_pore_vertex[v] = 1;
          is_imposed[v]     = 1;
        }
    if (conditions.fix_all_grains)
      std::fill(is_imposed.begin() + n_vertices, is_imposed.end(), 1);
    else
      for (const BoundaryFace &f : topo.boundary_faces)
      {
        const SideCondition &side = conditions[f.side];
        if (!side.fix_velocity)
          continue;
        const unsigned k = clusters.cluster_of[f.grain];
        const unsigned u = n_vertices + 2 * k + normal_component(f.side);
        if (is_imposed[u] && imposed_value[u] != side.velocity)
        {
          std::ostringstream m;
          const Side first =
              static_cast<Side>(std::min<int>(imposing_side[u], static_cast<int>(f.side)));
          const Side second =
              static_cast<Side>(std::max<int>(imposing_side[u], static_cast<int>(f.side)));
          m << "the RVE has locked: " << grain_label(clusters, k) << " spans the "
            << side_name(first) << " and " << side_name(second)
            << " sides, which impose different velocities";
          throw LockedError(m.str());
        }
        is_imposed[u]    = 1;
        imposed_value[u] = side.velocity;
        if (imposing_side[u] < 0)
          imposing_side[u] = static_cast<int>(f.side);
      }
    // A periodic RVE under a macroscopic load is free to translate: grain
    // 0's cluster is held at rest (V = D x + a fluctuation, one pinned).
    if (periodic && !conditions.fix_all_grains)
      for (unsigned d = 0; d < 2; ++d)
        is_imposed[n_vertices + 2 * clusters.cluster_of[0] + d] = 1;

    // Liquid components without an imposed pressure: if a uniform pressure in
    // them pushes no free grain, their level is undetermined (a sealed pocket).
    UnionFind components(n_vertices);
    for (const unsigned c : liquid_channels)
      components.unite(topo.channels[c].vertices[0], topo.channels[c].vertices[1]);
    for (const unsigned f : boundary_films)
      components.unite(topo.boundary_faces[f].vertices[0], topo.boundary_faces[f].vertices[1]);
    std::vector<char> referenced(n_vertices, 0);
    for (unsigned v = 0; v < n_vertices; ++v)
      if (is_liquid_vertex[v] && is_imposed[v])
        referenced[components.find(v)] = 1;
    std::vector<std::vector<double>> push(n_vertices); // per component root: force on free unknowns
    std::vector<double> face_total(n_vertices, 0);
    std::vector<unsigned> free_velocity_index(n_extended, invalid_index);
    unsigned n_free_velocities = 0;
    for (unsigned u = n_vertices; u < n_extended; ++u)
      if (!is_imposed[u])
        free_velocity_index[u] = n_free_velocities++;
    for (const unsigned c : liquid_channels)
    {
      const Channel &ch   = topo.channels[c];
      const unsigned root = components.find(ch.vertices[0]);
      if (referenced[root])
        continue;
      std::vector<double> &p = push[root];
      if (p.empty())
        p.assign(n_free_velocities, 0);
      face_total[root] += solid_faces_.channel[c][0].length() + solid_faces_.channel[c][1].length();
      // A film between two grains of one rigid cluster pushes it with no net
      // force: its two faces differ in length only by the clipping of
      // non-uniform solid (the vertex pockets close the contour). Counting
      // that difference left pockets enclosed by one cluster unpinned and
      // their pressure determined by it alone: a singular matrix (measured:
      // a cooled gs = 0.94 RVE without feeding at 2.96 % strain).
      if (clusters.cluster_of[ch.grains[0]] == clusters.cluster_of[ch.grains[1]])
        continue;
      for (unsigned side = 0; side < 2; ++side)
      {
        const unsigned k  = clusters.cluster_of[ch.grains[side]];
        const double L    = solid_faces_.channel[c][side].length();
        const double sign = side == 0 ? 1 : -1;
        for (unsigned d = 0; d < 2; ++d)
        {
          const unsigned f = free_velocity_index[n_vertices + 2 * k + d];
          if (f != invalid_index)
            p[f] += sign * L * ch.normal[d];
        }
      }
    }
    sealed_vertex.assign(n_vertices, 0);
    sealed_root.assign(n_vertices, invalid_index);
    n_sealed     = 0;
    datum_vertex = invalid_index;
    for (unsigned v = 0; v < n_vertices; ++v)
      if (is_liquid_vertex[v] && components.find(v) == v && !referenced[v])
      {
        double largest = 0;
        for (const double f : push[v])
          largest = std::max(largest, std::abs(f));
        if (largest <= 1e-9 * face_total[v])
        {
          sealed_vertex[v] = 1; // v is the smallest vertex of its component
          is_imposed[v]    = 1;
          // A periodic network needs one pressure datum anyway: its first
          // component is not a sealed pocket.
          if (!(periodic && v == components.find(0)))
            ++n_sealed;
          else
            datum_vertex = v;
        }
      }
    for (unsigned v = 0; v < n_vertices; ++v)
      if (is_liquid_vertex[v] && sealed_vertex[components.find(v)])
        sealed_root[v] = components.find(v);
    if (periodic && !conditions.fix_all_grains)
      macro_layout(state);

    // Rows of the matrix.
    const bool penalty = parameters.constraints == ConstraintMethod::penalty;
    row_of.assign(n_extended, -1);
    n_rows = 0;
    for (unsigned u = 0; u < n_extended; ++u)
    {
      const bool exists = u < n_vertices ? is_liquid_vertex[u] != 0 : !conditions.fix_all_grains;
      if (exists && (!is_imposed[u] || penalty))
        row_of[u] = static_cast<int>(n_rows++);
    }

    // Pattern: the union of the element cliques, built row by row from the
    // elements each row belongs to (no triplet list: at 10^6 grains that
    // would be 1.7 GB). Symmetric, so the column lists are the row lists.
    element_unknowns.resize(element_channels.size());
    auto &extended = element_unknowns;
    for (std::size_t e = 0; e < element_channels.size(); ++e)
    {
      const Channel &c  = topo.channels[element_channels[e]];
      const unsigned ka = clusters.cluster_of[c.grains[0]], kb = clusters.cluster_of[c.grains[1]];
      extended[e] = { c.vertices[0],           c.vertices[1],       n_vertices + 2 * ka,
                      n_vertices + 2 * ka + 1, n_vertices + 2 * kb, n_vertices + 2 * kb + 1 };
    }
    // A film couples its two vertices with its grain's velocity (the face
    // pressure, the drag); with all grains fixed only the pressures.
    film_unknowns.resize(boundary_films.size());
    for (std::size_t e = 0; e < boundary_films.size(); ++e)
    {
      const BoundaryFace &face = topo.boundary_faces[boundary_films[e]];
      const unsigned k         = clusters.cluster_of[face.grain];
      film_unknowns[e]         = {
                face.vertices[0], face.vertices[1], n_vertices + 2 * k, n_vertices + 2 * k + 1
      };
    }
    // Cliques: element e (channel) or n_elements + f (boundary film), as lists of rows.
    const std::size_t n_elements = element_channels.size();
    const auto clique            = [&](const std::size_t e, std::array<int, 6> &rows)
    {
      unsigned n = 0;
      if (e < n_elements)
        for (const unsigned u : extended[e])
          rows[n++] = row_of[u];
      else
        for (const unsigned u : film_unknowns[e - n_elements])
          rows[n++] = u < n_vertices || !conditions.fix_all_grains ? row_of[u] : -1;
      return n;
    };
    std::vector<int> start(n_rows + 1, 0);
    std::array<int, 6> rows;
    for (std::size_t e = 0; e < n_elements + boundary_films.size(); ++e)
    {
      const unsigned n = clique(e, rows);
      for (unsigned k = 0; k < n; ++k)
        if (rows[k] >= 0 && std::find(rows.begin(), rows.begin() + k, rows[k]) == rows.begin() + k)
          ++start[rows[k] + 1];
    }
    for (unsigned r = 0; r < n_rows; ++r)
      start[r + 1] += start[r];
    std::vector<unsigned> member(start[n_rows]);
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (std::size_t e = 0; e < n_elements + boundary_films.size(); ++e)
      {
        const unsigned n = clique(e, rows);
        for (unsigned k = 0; k < n; ++k)
          if (rows[k] >= 0 &&
              std::find(rows.begin(), rows.begin() + k, rows[k]) == rows.begin() + k)
            member[fill[rows[k]]++] = static_cast<unsigned>(e);
      }
    }
    std::vector<int> outer(n_rows + 1, 0), inner;
    inner.reserve(14 * std::size_t(n_rows));
    std::vector<int> columns;
    for (unsigned r = 0; r < n_rows; ++r)
    {
      columns.assign(1, static_cast<int>(r));
      for (int m = start[r]; m < start[r + 1]; ++m)
      {
        const unsigned n = clique(member[m], rows);
        for (unsigned k = 0; k < n; ++k)
          if (rows[k] >= 0)
            columns.push_back(rows[k]);
      }
      std::sort(columns.begin(), columns.end());
      columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
      inner.insert(inner.end(), columns.begin(), columns.end());
      outer[r + 1] = static_cast<int>(inner.size());
    }
    std::vector<unsigned>().swap(member);
    std::vector<double> zeros(inner.size(), 0.);
    matrix = Eigen::Map<const Eigen::SparseMatrix<double>>(
        n_rows, n_rows, static_cast<int>(inner.size()), outer.data(), inner.data(), zeros.data());
    matrix.makeCompressed();

    const auto slot = [&](const int r, const int q) -> int
    {
      const int *inner = matrix.innerIndexPtr();
      const int begin = matrix.outerIndexPtr()[q], end = matrix.outerIndexPtr()[q + 1];
      return static_cast<int>(std::lower_bound(inner + begin, inner + end, r) - inner);
    };
    slots.resize(element_channels.size());
    for (std::size_t e = 0; e < element_channels.size(); ++e)
      for (unsigned r = 0; r < 6; ++r)
        for (unsigned q = 0; q < 6; ++q)
        {
          const int R = row_of[extended[e][r]], Q = row_of[extended[e][q]];
          slots[e][6 * r + q] = (R >= 0 && Q >= 0) ? slot(R, Q) : -1;
        }
    film_slots.resize(boundary_films.size());
    for (std::size_t e = 0; e < boundary_films.size(); ++e)
      for (unsigned r = 0; r < 4; ++r)
        for (unsigned q = 0; q < 4; ++q)
        {
          const bool exists = (r < 2 && q < 2) || !conditions.fix_all_grains;
          const int R = row_of[film_unknowns[e][r]], Q = row_of[film_unknowns[e][q]];
          film_slots[e][4 * r + q] = (exists && R >= 0 && Q >= 0) ? slot(R, Q) : -1;
        }

    // Junction frame: each liquid vertex moves with the mean of the grains
    // of its elements (channels, bridges, films), counted once each.
    junction_start.assign(junctions ? n_vertices + 1 : 1, 0);
    junction_cluster.clear();
    junction_weight.clear();
    junction_slots.clear();
    if (junctions)
    {
      std::vector<std::vector<unsigned>> grains_at(n_vertices);
      for (const unsigned c : element_channels)
        for (const unsigned v : topo.channels[c].vertices)
          for (const unsigned g : topo.channels[c].grains)
            grains_at[v].push_back(g);
      for (const unsigned f : boundary_films)
        for (const unsigned v : topo.boundary_faces[f].vertices)
          grains_at[v].push_back(topo.boundary_faces[f].grain);
      for (unsigned v = 0; v < n_vertices; ++v)
      {
        std::vector<unsigned> &g = grains_at[v];
        std::sort(g.begin(), g.end());
        g.erase(std::unique(g.begin(), g.end()), g.end());
        const std::size_t first = junction_cluster.size();
        if (is_liquid_vertex[v])
          for (const unsigned grain : g)
          {
            const unsigned k = clusters.cluster_of[grain];
            const auto end   = junction_cluster.end();
            const auto found = std::find(junction_cluster.begin() + first, end, k);
            if (found != end)
              junction_weight[found - junction_cluster.begin()] += 1. / g.size();
            else
            {
              junction_cluster.push_back(k);
              junction_weight.push_back(1. / g.size());
            }
          }
        junction_start[v + 1] = static_cast<unsigned>(junction_cluster.size());
      }
      junction_slots.resize(junction_cluster.size());
      for (unsigned v = 0; v < n_vertices; ++v)
        for (unsigned m = junction_start[v]; m < junction_start[v + 1]; ++m)
          for (unsigned d = 0; d < 2; ++d)
          {
            const int P = row_of[v], V = row_of[n_vertices + 2 * junction_cluster[m] + d];
            junction_slots[m][d]     = (P >= 0 && V >= 0) ? slot(P, V) : -1;
            junction_slots[m][2 + d] = (P >= 0 && V >= 0) ? slot(V, P) : -1;
          }
    }
    diagonal_slot.resize(n_rows);
    for (unsigned r = 0; r < n_rows; ++r)
      diagonal_slot[r] = slot(static_cast<int>(r), static_cast<int>(r));
  }

  double
  NetworkSystem::element(const NetworkState &state,
                         const BoundaryConditions &conditions,
                         const std::vector<double> &shrinkage_velocity,
                         const std::size_t e,
                         Eigen::Matrix<double, 6, 6> &K,
                         Eigen::Matrix<double, 6, 1> &offset) const
  {
    const unsigned c_index         = element_channels[e];
    const Channel &c               = topo.channels[c_index];
    const ChannelGeometry geometry = channel_geometry(topo, solid, solid_faces_, state, c_index);
    // A bridge is solid: no film, only the motion of its end sections and
    // the vertex pressures on them (the antisymmetric part of E).
    const bool bridge = e >= liquid_channels.size();
    if (bridge)
    {
      rotate_to_global(c, channel_matrix(geometry.h, geometry.overlap, ChannelCoefficients()), K);
      offset.setZero();
      if (conditions.macro.active)
        macro_offset(state, e, conditions.macro.strain_rate, K, offset);
      return geometry.h;
    }
    if (!(geometry.h > 0))
    {
      std::ostringstream m;
      m << "channel " << c_index << " between grains " << c.grains[0] << " and " << c.grains[1]
        << " has closed through (half-width " << geometry.h << " m): the grains interpenetrate";
      throw MechanicsError(m.str());
    }
    // Rounded corners shorten the films (coefficients), not the faces the
    // pressures act on (geometry.overlap), so contours stay closed.
    const ChannelCoefficients coefficients = channel_coefficients(
        geometry.h,
        film_overlap(solid_faces_, c_index, geometry.relative_displacement.dot(c.tangent), geometry.overlap),
        channel_material(parameters.material, solid_faces_, c_index));
    const Eigen::Matrix<double, 6, 6> E =
        channel_matrix(geometry.h, geometry.overlap, coefficients);
    rotate_to_global(c, E, K);
    // Known local offsets: shrinkage of the faces, the mean pressure field.
    Eigen::Matrix<double, 6, 1> s = Eigen::Matrix<double, 6, 1>::Zero();
    if (!shrinkage_velocity.empty())
    {
      s[2] = -shrinkage_velocity[c_index];
      s[3] = shrinkage_velocity[c_index];
    }
    s[0] = conditions.pressure_gradient.dot(c.end_points[0]);
    s[1] = conditions.pressure_gradient.dot(c.end_points[1]);
    if (s.isZero(0))
      offset.setZero();
    else
      offset = local_from_global(c).transpose() * (E * s);
    if (conditions.macro.active)
      macro_offset(state, e, conditions.macro.strain_rate, K, offset);
    return geometry.h;
  }

  NetworkSolution
  NetworkSystem::solve(const NetworkState &state,
                       const BoundaryConditions &conditions,
                       const std::vector<double> &shrinkage_velocity)
  {
    NetworkSolution solution;
    solve(state, conditions, shrinkage_velocity, solution);
    return solution;
  }

  void
  NetworkSystem::solve(const NetworkState &state,
                       const BoundaryConditions &conditions,
                       const std::vector<double> &shrinkage_velocity,
                       NetworkSolution &solution)
  {
    const auto start = Clock::now();
    if (state.displacement.size() != topo.n_grains() || state.bridged.size() != topo.n_channels() ||
        (!state.pore.empty() &&
         (state.pore.size() != topo.n_channels() || state.pore_pressure.size() != topo.n_channels())))
      throw std::invalid_argument(
          "NetworkSystem::solve: the state does not belong to this topology");
    if (!shrinkage_velocity.empty() && shrinkage_velocity.size() != topo.n_channels())
      throw std::invalid_argument(
          "NetworkSystem::solve: one shrinkage velocity per channel expected");
    if (topo.boundary != BoundaryKind::periodic && conditions.pressure_gradient.squaredNorm() != 0)
      throw std::invalid_argument(
          "NetworkSystem::solve: a mean pressure gradient needs a periodic RVE; "
          "impose side pressures on a box RVE");

    bool rebuild = row_of.empty() || layout_stale || state.bridged != bridged_in_layout ||
                   state.pore != pores_in_layout ||
                   conditions.fix_all_grains != layout_fix_all_grains;
    std::vector<unsigned> signature;
    for (const Side s : all_sides)
      signature.push_back(2 * conditions[s].fix_velocity + conditions[s].fix_pressure);
    rebuild = rebuild || signature != layout_signature;
    if (rebuild)
    {
      build_layout(state, conditions);
      layout_signature = signature;
      layout_stale     = false;
    }
    const auto after_layout = Clock::now();
    phases.layout += std::chrono::duration<double>(after_layout - start).count();

    const unsigned n_vertices = topo.n_vertices();
    const unsigned n_clusters = clusters.n_clusters();
    const unsigned n_extended = n_vertices + 2 * n_clusters;
    const bool symmetric      = parameters.solver.symmetry == MatrixSymmetry::symmetric_indefinite;
    const bool penalty        = parameters.constraints == ConstraintMethod::penalty;

    // Known values of imposed unknowns, and externally applied forces. The
    // pressures are solved for relative to the reference pressure P_ref
    // (P_0 in the tension test): a uniform pressure moves no grain, so
    // taking it out keeps large P_0 from swamping the viscous pressures in
    // rounding (exact Terzaghi invariance).
    const double reference = conditions.reference_pressure;
    Eigen::VectorXd &known = work.known;
    known.setZero(n_extended);
    for (unsigned v = 0; v < n_vertices; ++v)
    {
      known[v] = 0; // the reference pressure, in the gauge below
      if (topo.boundary != BoundaryKind::periodic)
        for (const Side s : all_sides)
          if ((topo.vertices[v].sides & side_bit(s)) && conditions[s].fix_pressure)
            known[v] = conditions[s].pressure - reference;
    }
    Eigen::VectorXd &applied = work.applied;
    applied.setZero(n_extended);
    if (!conditions.vertex_supply.empty())
    {
      if (conditions.vertex_supply.size() != n_vertices)
        throw std::invalid_argument("NetworkSystem::solve: one vertex supply per vertex expected");
      std::vector<double> &pocket_supply = work.pocket_supply;
      pocket_supply.assign(n_vertices, 0);
      for (unsigned v = 0; v < n_vertices; ++v)
      {
        const double q = conditions.vertex_supply[v];
        if (q == 0)
          continue;
        if (!is_liquid_vertex[v])
        {
          std::ostringstream m;
          m << "vertex " << v << " is supplied " << q
            << " m^2/s of liquid but has no liquid channel";
          throw MechanicsError(m.str());
        }
        applied[v] = q;
        if (sealed_root[v] != invalid_index)
          pocket_supply[sealed_root[v]] += q;
      }
      for (unsigned v = 0; v < n_vertices; ++v)
        if (pocket_supply[v] != 0)
        {
          std::ostringstream m;
          m << "the liquid pocket of vertex " << v
            << " is sealed (its pressure moves no grain) but is supplied " << pocket_supply[v]
            << " m^2/s of liquid: no solution";
          throw MechanicsError(m.str());
        }
    }
    if (!conditions.grain_force.empty())
    {
      if (conditions.grain_force.size() != topo.n_grains())
        throw std::invalid_argument("NetworkSystem::solve: one grain force per grain expected");
      if (!conditions.fix_all_grains)
        for (unsigned g = 0; g < topo.n_grains(); ++g)
        {
          const unsigned k = clusters.cluster_of[g];
          applied[n_vertices + 2 * k] += conditions.grain_force[g].x();
          applied[n_vertices + 2 * k + 1] += conditions.grain_force[g].y();
        }
    }
    if (conditions.macro.active)
    {
      // The liquid a drained RVE draws from the macro scale, spread by the weights.
      macro_weights(state, conditions);
      double Q = 0;
      if (conditions.macro.feeding == MacroFeeding::drained)
      {
        Q = conditions.macro.strain_rate.trace() * deformed_area(topo.box, state.displacement_gradient);
        // The faces' shrinkage beta v* opens every film on both sides.
        if (!shrinkage_velocity.empty())
          for (const unsigned c : liquid_channels)
            Q += shrinkage_velocity[c] *
                 (solid_faces_.channel[c][0].length() + solid_faces_.channel[c][1].length());
      }
      for (unsigned v = 0; v < n_vertices; ++v)
        applied[v] += macro_weight[v] * Q;
      solution.macro.liquid_supply = Q;
    }
    if (!conditions.fix_all_grains)
      for (unsigned f = 0; f < topo.n_boundary_faces(); ++f)
      {
        const BoundaryFace &face  = topo.boundary_faces[f];
        const SideCondition &side = conditions[face.side];
        const unsigned k          = clusters.cluster_of[face.grain];
        if (side.fix_velocity)
          known[n_vertices + 2 * k + normal_component(face.side)] = side.velocity;
        // In the gauge p - P_ref every boundary face also carries +P_ref L_b n
        // (the closed contour moves the uniform part to the boundary). A face
        // with a film is pressed by the film's liquid (its element, whose
        // P_ref part closes the contour), not by the side's pressure.
        if (face_has_film[f])
          continue;
        const Point force = -(side.grain_pressure - reference) * solid_faces_.boundary_length[f] *
                            outward_normal(face.side);
        applied[n_vertices + 2 * k] += force.x();
        applied[n_vertices + 2 * k + 1] += force.y();
      }

    // Pores: the gas pushes both faces at the pore's pressure; a vertex
    // touching several pores takes the highest (the least suction).
    work.pore_assigned.assign(pore_channels.empty() ? 0 : n_vertices, 0);
    for (const unsigned c : pore_channels)
    {
      const Channel &ch = topo.channels[c];
      const double h    = channel_geometry(topo, solid, solid_faces_, state, c).h;
      if (!(h > 0))
      {
        std::ostringstream m;
        m << "pore channel " << c << " between grains " << ch.grains[0] << " and " << ch.grains[1]
          << " has closed through (half-width " << h << " m): the grains interpenetrate";
        throw MechanicsError(m.str());
      }
      const double p = state.pore_pressure[c] - reference;
      for (const unsigned v : ch.vertices)
        if (is_pore_vertex[v])
        {
          known[v]              = work.pore_assigned[v] ? std::max(known[v], p) : p;
          work.pore_assigned[v] = 1;
        }
      // In the junction frame the pore's end sections are sides of its
      // vertices' regions too: the pore then enters below as an element
      // holding the gas at p on its faces and end sections.
      if (!conditions.fix_all_grains && junction_start.size() <= 1)
        for (unsigned side = 0; side < 2; ++side)
        {
          // Force of grain a on the gas +p L_a n, of grain b -p L_b n (as a film's).
          const unsigned k = clusters.cluster_of[ch.grains[side]];
          const Point on_gas =
              (side == 0 ? 1. : -1.) * p * solid_faces_.channel[c][side].length() * ch.normal;
          applied[n_vertices + 2 * k] -= on_gas.x();
          applied[n_vertices + 2 * k + 1] -= on_gas.y();
        }
    }

    // Assemble. Mass rows are negated in the symmetric form.
    std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), 0.);
    Eigen::VectorXd &rhs = work.rhs;
    rhs.setZero(n_rows);
    for (unsigned u = 0; u < n_extended; ++u)
      if (row_of[u] >= 0)
        rhs[row_of[u]] = (symmetric && u < n_vertices ? -1 : 1) * applied[u];

    // Element matrices are not stored (at 10^6 grains they would be 0.9 GB):
    // the balance pass after the solve computes them again.
    const std::size_t n_elements     = element_channels.size();
    const auto &extended             = element_unknowns;
    const bool junctions             = junction_start.size() > 1;
    std::vector<double> &half_widths = solution.channel_half_width;
    half_widths.assign(topo.n_channels(), 0);
    for (unsigned c = 0; c < topo.n_channels(); ++c)
      if (state.bridged[c] || is_pore(state, c))
        half_widths[c] = channel_geometry(topo, solid, solid_faces_, state, c).h;
    std::vector<Point> &closure = work.closure;
    if (junctions)
      closure.assign(n_vertices, Point::Zero());
    double *values = matrix.valuePtr();
    // Adds K(r, q) of unknowns (row u, column w) at a known slot, or moves a known column to the
    // rhs.
    const auto scatter = [&](const unsigned u, const unsigned w, const int slot, const double k)
    {
      const int R = row_of[u];
      if (R < 0)
        return;
      const double sign = (symmetric && u < n_vertices) ? -1 : 1;
      if (slot >= 0)
        values[slot] += sign * k;
      else if (is_imposed[w] && !penalty)
        rhs[R] -= sign * k * known[w];
    };
    Eigen::Matrix<double, 6, 6> K;
    Eigen::Matrix<double, 6, 1> offset;
    for (std::size_t e = 0; e < n_elements; ++e)
    {
      half_widths[element_channels[e]] =
          element(state, conditions, shrinkage_velocity, e, K, offset);
      for (unsigned r = 0; r < 6; ++r)
      {
        const int R = row_of[extended[e][r]];
        if (R < 0)
          continue;
        const double sign = (symmetric && r < 2) ? -1 : 1;
        rhs[R] -= sign * offset[r];
        for (unsigned q = 0; q < 6; ++q)
          scatter(extended[e][r], extended[e][q], slots[e][6 * r + q], K(r, q));
      }
      if (junctions)
        for (unsigned r = 0; r < 2; ++r)
          closure[extended[e][r]] += Point(K(r, 2) + K(r, 4), K(r, 3) + K(r, 5));
    }

    // Junction frame: a pore is a closed contour (its faces and its two end
    // sections) of gas at its pressure p. Its end sections are sides of the
    // vertex regions it touches, so they enter those regions' closure (else
    // a side's gap or a free side's mouth took them, and the side was pushed
    // by a section no grain felt: issue 12 (b)); the gas presses its faces
    // and sections, the antisymmetric element at (p, p), a known force that
    // sums to zero over the two grains.
    if (junctions)
      for (const unsigned c : pore_channels)
      {
        const Channel &ch              = topo.channels[c];
        const ChannelGeometry geometry = channel_geometry(topo, solid, solid_faces_, state, c);
        rotate_to_global(ch, channel_matrix(geometry.h, geometry.overlap, ChannelCoefficients()), K);
        // The gas at its vertices' pressure: a vertex shared by two pores
        // takes the higher one (above), and its region presses both.
        double p[2];
        for (unsigned r = 0; r < 2; ++r)
        {
          const unsigned v = ch.vertices[r];
          p[r]             = is_imposed[v] && is_liquid_vertex[v] ? known[v]
                                                                  : state.pore_pressure[c] - reference;
          if (is_liquid_vertex[v])
            closure[v] += Point(K(r, 2) + K(r, 4), K(r, 3) + K(r, 5));
        }
        for (unsigned side = 0; side < 2; ++side)
        {
          const unsigned k = clusters.cluster_of[ch.grains[side]];
          for (unsigned d = 0; d < 2; ++d)
          {
            const unsigned u   = n_vertices + 2 * k + d;
            const double force = -(K(2 + 2 * side + d, 0) * p[0] + K(2 + 2 * side + d, 1) * p[1]);
            applied[u] += force;
            if (row_of[u] >= 0)
              rhs[row_of[u]] += force;
          }
        }
      }

    // Boundary films: half channels between a face and its side (boundary_film.h).
    for (std::size_t e = 0; e < boundary_films.size(); ++e)
    {
      const unsigned f         = boundary_films[e];
      const BoundaryFace &face = topo.boundary_faces[f];
      const BoundaryFilm film  = film_of(f);
      const Eigen::Matrix4d F  = film_matrix(film);
      const auto &unknowns     = film_unknowns[e];
      const unsigned n_film    = conditions.fix_all_grains ? 2 : 4;
      const double wall_velocity =
          conditions.fix_all_grains ? 0. : side_normal_velocity(conditions, face.side);
      for (unsigned r = 0; r < n_film; ++r)
        for (unsigned q = 0; q < n_film; ++q)
          scatter(unknowns[r], unknowns[q], film_slots[e][4 * r + q], F(r, q));
      for (unsigned r = 0; r < 2; ++r)
      {
        // The side's own motion (known): (L_b/2) V_w drawn from each vertex.
        const int R = row_of[unknowns[r]];
        if (R >= 0)
          rhs[R] -= (symmetric ? -1 : 1) * 0.5 * film.length * wall_velocity;
        if (junctions)
          closure[unknowns[r]] += film_sweep(film, r);
      }
    }

    // Junction frame: what the elements' end sections leave open around a
    // vertex region is a side of the RVE (moving with its imposed normal
    // velocity) or an open mouth (moving with the vertex's grains).
    if (junctions)
      junction_terms(conditions, reference, applied, rhs, scatter);
    const auto after_elements = Clock::now();
    phases.elements += std::chrono::duration<double>(after_elements - after_layout).count();

    // Free unknowns with nothing on their diagonal cannot be solved for.
    for (unsigned u = 0; u < n_extended; ++u)
    {
      const int R = row_of[u];
      if (R < 0 || values[diagonal_slot[R]] != 0 || (penalty && is_imposed[u]))
        continue;
      std::ostringstream m;
      if (u < n_vertices)
        m << "vertex " << u << " has no liquid conductance: its pressure is undetermined";
      else
        m << grain_label(clusters, (u - n_vertices) / 2) << " is free in "
          << ((u - n_vertices) % 2 ? "Y" : "X")
          << ": no liquid film resists its motion and nothing is imposed on it";
      throw MechanicsError(m.str());
    }
    if (penalty)
      for (unsigned u = 0; u < n_extended; ++u)
        if (row_of[u] >= 0 && is_imposed[u])
        {
          // An imposed unknown nothing resists (an empty diagonal) is held by
          // the penalty alone: relative to 1, the unit of the scaled system.
          const int R        = row_of[u];
          const double base  = values[diagonal_slot[R]] != 0 ? values[diagonal_slot[R]] : 1.;
          const double large = parameters.penalty_factor * base;
          values[diagonal_slot[R]] += large;
          rhs[R] += large * known[u];
        }

    // Symmetric diagonal scaling to unit diagonal: the nondimensional system.
    Eigen::VectorXd &scale = work.scale;
    scale.resize(n_rows);
    for (unsigned r = 0; r < n_rows; ++r)
      scale[r] = 1 / std::sqrt(std::abs(values[diagonal_slot[r]]));
    for (int q = 0; q < matrix.outerSize(); ++q)
      for (int p = matrix.outerIndexPtr()[q]; p < matrix.outerIndexPtr()[q + 1]; ++p)
        values[p] *= scale[matrix.innerIndexPtr()[p]] * scale[q];
    Eigen::VectorXd &scaled_rhs = rhs; // scaled in place
    scaled_rhs.array() *= scale.array();
    assembly_time += seconds_since(start);
    phases.scaling += seconds_since(after_elements);

    Eigen::VectorXd &x           = work.x;
    double direct_backward_error = 0;
    solution.refinement_steps    = 0;
    solution.componentwise_backward_error = solution.initial_componentwise_backward_error = 0;
    try
    {
      // Nothing to solve for (every channel bridged, grains fixed): no liquid moves.
      if (n_rows == 0)
        x.resize(0);
      else
      {
        solver.factorize_borrowed(matrix); // kept unchanged until the next solve
        solver.solve(scaled_rhs, x);
        direct_backward_error = solver.statistics().last_backward_error;
        refine(scaled_rhs, x, solution);
        x.array() *= scale.array();
      }
    }
    catch (const SolverError &error)
    {
      std::ostringstream m;
      m << error.what();
      if (error.unknown() != SolverError::invalid_unknown)
        for (unsigned u = 0; u < n_extended; ++u)
          if (row_of[u] == static_cast<int>(error.unknown()))
          {
            if (u < n_vertices)
              m << " (the pressure of vertex " << u << ")";
            else
              m << " (the " << ((u - n_vertices) % 2 ? "Y" : "X") << "-velocity of "
                << grain_label(clusters, (u - n_vertices) / 2) << ")";
          }
      throw MechanicsError(m.str());
    }
    const auto after_solve = Clock::now();

    // Extended solution and the balances, channel by channel.
    Eigen::VectorXd &value = work.value;
    value                  = known;
    for (unsigned u = 0; u < n_extended; ++u)
      if (row_of[u] >= 0)
        value[u] = x[row_of[u]];
    Eigen::VectorXd &total = work.total, &magnitude = work.magnitude;
    total                    = -applied;
    magnitude                = applied.cwiseAbs();
    solution.dissipation     = 0;
    solution.mass_imbalance  = 0;
    solution.force_imbalance = 0;
    solution.worst_mass_vertex = invalid_index;
    solution.side_reaction   = { { 0, 0, 0, 0 } };
    solution.pore_supply     = 0;
    solution.vertex_region_rate = 0;
    solution.channel_flux.assign(topo.n_channels(), { 0, 0 });
    solution.channel_force.assign(topo.n_channels(), { Point::Zero(), Point::Zero() });
    solution.face_flux.assign(topo.n_boundary_faces(), 0);
    solution.side_liquid_force = { { 0, 0, 0, 0 } };
    solution.side_length       = { { 0, 0, 0, 0 } };
    if (!conditions.fix_all_grains)
      for (unsigned f = 0; f < topo.n_boundary_faces(); ++f)
        if (conditions[topo.boundary_faces[f].side].fix_velocity)
          solution.side_length[static_cast<unsigned>(topo.boundary_faces[f].side)] +=
              solid_faces_.boundary_length[f];
    // Junction frame: every liquid vertex moves with the mean of its grains.
    std::vector<Point> &junction_velocity = work.junction_velocity;
    if (junctions)
    {
      junction_velocity.assign(n_vertices, Point::Zero());
      for (unsigned v = 0; v < n_vertices; ++v)
        for (unsigned m = junction_start[v]; m < junction_start[v + 1]; ++m)
          junction_velocity[v] +=
              junction_weight[m] * Point(value[n_vertices + 2 * junction_cluster[m]],
                                         value[n_vertices + 2 * junction_cluster[m] + 1]);
    }
    for (std::size_t e = 0; e < n_elements; ++e)
    {
      const unsigned c_index = element_channels[e];
      element(state, conditions, shrinkage_velocity, e, K, offset);
      Eigen::Matrix<double, 6, 1> local;
      for (unsigned r = 0; r < 6; ++r)
        local[r] = value[extended[e][r]];
      const Eigen::Matrix<double, 6, 1> w     = K * local + offset;
      const Eigen::Matrix<double, 6, 1> terms = K.cwiseAbs() * local.cwiseAbs() + offset.cwiseAbs();
      for (unsigned r = 0; r < 6; ++r)
      {
        total[extended[e][r]] += w[r];
        magnitude[extended[e][r]] += terms[r];
      }
      if (e >= liquid_channels.size())
        continue; // a bridge: no flux, no dissipation
      solution.channel_flux[c_index] = { w[0], w[1] };
      if (junctions)
        for (unsigned r = 0; r < 2; ++r)
          solution.channel_flux[c_index][r] -=
              Point(K(r, 2) + K(r, 4), K(r, 3) + K(r, 5)).dot(junction_velocity[extended[e][r]]);
      // Back from the gauge: the reference pressure on both faces.
      const Channel &c                = topo.channels[c_index];
      solution.channel_force[c_index] = {
        Point(w[2], w[3]) + reference * solid_faces_.channel[c_index][0].length() * c.normal,
        Point(w[4], w[5]) - reference * solid_faces_.channel[c_index][1].length() * c.normal
      };
      solution.dissipation += local.dot(w); // U^T E U = U^T S U (A is antisymmetric)
    }

    // Pores: the gas on both faces (absolute pressure, like the films' forces).
    for (const unsigned c : pore_channels)
    {
      const Channel &ch         = topo.channels[c];
      const double p            = state.pore_pressure[c];
      solution.channel_force[c] = { p * solid_faces_.channel[c][0].length() * ch.normal,
                                    -p * solid_faces_.channel[c][1].length() * ch.normal };
    }

    for (std::size_t e = 0; e < boundary_films.size(); ++e)
    {
      const unsigned f         = boundary_films[e];
      const BoundaryFace &face = topo.boundary_faces[f];
      const BoundaryFilm film  = film_of(f);
      const Eigen::Matrix4d F  = film_matrix(film);
      const auto &unknowns     = film_unknowns[e];
      const unsigned n_film    = conditions.fix_all_grains ? 2 : 4;
      const double wall_velocity =
          conditions.fix_all_grains ? 0. : side_normal_velocity(conditions, face.side);
      Eigen::Vector4d local = Eigen::Vector4d::Zero();
      for (unsigned r = 0; r < n_film; ++r)
        local[r] = value[unknowns[r]];
      Eigen::Vector4d w           = F * local;
      const Eigen::Vector4d terms = F.cwiseAbs() * local.cwiseAbs();
      for (unsigned r = 0; r < 2; ++r)
      {
        w[r] += 0.5 * film.length * wall_velocity;
        magnitude[unknowns[r]] += std::abs(0.5 * film.length * wall_velocity);
      }
      for (unsigned r = 0; r < n_film; ++r)
      {
        total[unknowns[r]] += w[r];
        magnitude[unknowns[r]] += terms[r];
      }
      double along = 0.5 * (w[0] - w[1]);
      if (junctions)
        along -= 0.5 * (film_sweep(film, 0).dot(junction_velocity[unknowns[0]]) -
                        film_sweep(film, 1).dot(junction_velocity[unknowns[1]]));
      solution.face_flux[f] = along;
      solution.dissipation += film.conductance * (local[0] - local[1]) * (local[0] - local[1]);
      // The film presses the side with its absolute pressure.
      const unsigned d = normal_component(face.side);
      solution.side_liquid_force[static_cast<unsigned>(face.side)] -=
          0.5 * film.length * (local[0] + local[1] + 2 * reference) * film.normal[d];
    }
    if (junctions)
      junction_balances(conditions, reference, value, junction_velocity, solution);

    solution.vertex_pressure.resize(n_vertices);
    solution.vertex_supply.assign(n_vertices, 0);
    solution.sealed_supply.assign(n_vertices, 0);
    solution.vertex_is_liquid = is_liquid_vertex;
    const Point gradient      = conditions.pressure_gradient;
    // A root's row is the sum of its network's rows (mass conservation):
    // its residual is measured against their summed magnitudes, not its
    // own (which made round-off in a dense network look like imbalance).
    std::vector<double> network_magnitude(n_vertices, 0);
    for (unsigned v = 0; v < n_vertices; ++v)
      if (is_liquid_vertex[v] && sealed_root[v] != invalid_index)
        network_magnitude[sealed_root[v]] += magnitude[v];
    for (unsigned v = 0; v < n_vertices; ++v)
    {
      solution.vertex_pressure[v] = reference + value[v] + gradient.dot(topo.vertices[v].position);
      if (!is_liquid_vertex[v])
        continue;
      if (is_pore_vertex[v])
        solution.pore_supply += total[v];
      else if (is_imposed[v] && !sealed_vertex[v])
        solution.vertex_supply[v] = total[v];
      else
      {
        // Free vertices, and the pinned root of each sealed pocket: its
        // balance is the pocket's volume rate, which pinning does not enforce.
        const double scale = sealed_root[v] == v ? network_magnitude[v] : magnitude[v];
        if (scale > 0 && std::abs(total[v]) / scale > solution.mass_imbalance)
        {
          solution.mass_imbalance    = std::abs(total[v]) / scale;
          solution.worst_mass_vertex = v;
        }
      }
      if (n_sealed > 0 && sealed_root[v] == v)
        solution.sealed_supply[v] = total[v];
    }
    solution.cluster_reaction.assign(n_clusters, Point::Zero());
    for (unsigned k = 0; k < n_clusters; ++k)
      for (unsigned d = 0; d < 2; ++d)
      {
        const unsigned u = n_vertices + 2 * k + d;
        if (is_imposed[u])
        {
          solution.cluster_reaction[k][d] = total[u];
          if (imposing_side[u] >= 0)
            solution.side_reaction[imposing_side[u]] += total[u];
        }
        else if (magnitude[u] > 0)
          solution.force_imbalance =
              std::max(solution.force_imbalance, std::abs(total[u]) / magnitude[u]);
      }
    solution.grain_velocity.resize(topo.n_grains());
    for (unsigned g = 0; g < topo.n_grains(); ++g)
    {
      const unsigned k           = clusters.cluster_of[g];
      solution.grain_velocity[g] = Point(value[n_vertices + 2 * k], value[n_vertices + 2 * k + 1]);
    }
    solution.backward_error   = direct_backward_error; // of the direct solve (the refinement's corrections have their own)
    solution.n_sealed_pockets = n_sealed;
    solution.sealed_root      = sealed_root;
    solution.datum_vertex     = datum_vertex;
    if (conditions.macro.active)
      macro_balances(state, conditions, solution);
    for (const double p : solution.vertex_pressure)
      if (!std::isfinite(p))
        throw MechanicsError("non-finite pressure after the solve");
    assembly_time += seconds_since(after_solve);
    phases.balances += seconds_since(after_solve);
  }
} // namespace hottear::micro
