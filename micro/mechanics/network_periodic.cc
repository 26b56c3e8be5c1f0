// A periodic RVE under a macroscopic load (docs/theory.md section 11): the
// image velocities D F o of the grains across periodic sides, the mass
// balance of each vertex in its own frame, the liquid supply from the macro
// scale, the mean-pressure gauge, the stresses work-conjugate to D and the
// tangent from more right-hand sides on the step's factorization.

#include <micro/mechanics/network_system.h>

#include <cmath>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** The nearest whole-period vector to @p d (the difference of two images of one point). */
    Point
    lattice_vector(const Box &box, const Point &d)
    {
      return Point(std::round(d.x() / box.width) * box.width,
                   std::round(d.y() / box.height) * box.height);
    }

    /** Voigt (xx, yy, xy) of the symmetric part of @p M. */
    Eigen::Vector3d
    voigt(const Eigen::Matrix2d &M)
    {
      return Eigen::Vector3d(M(0, 0), M(1, 1), 0.5 * (M(0, 1) + M(1, 0)));
    }
  } // namespace

  void
  NetworkSystem::macro_layout(const NetworkState &state)
  {
    // A rigid cluster bridged to its own periodic image spans the cell: it
    // cannot follow a strain rate that stretches that period.
    const unsigned n_grains = topo.n_grains();
    std::vector<Point> image(n_grains, Point::Zero());
    std::vector<char> seen(n_grains, 0);
    std::vector<std::vector<std::pair<unsigned, Point>>> across(n_grains);
    for (unsigned c = 0; c < topo.n_channels(); ++c)
      if (state.bridged[c])
      {
        const Channel &ch = topo.channels[c];
        across[ch.grains[0]].emplace_back(ch.grains[1], ch.offset);
        across[ch.grains[1]].emplace_back(ch.grains[0], -ch.offset);
      }
    std::vector<unsigned> stack;
    for (unsigned g = 0; g < n_grains; ++g)
    {
      if (seen[g])
        continue;
      seen[g] = 1;
      stack.assign(1, g);
      while (!stack.empty())
      {
        const unsigned a = stack.back();
        stack.pop_back();
        for (const auto &[b, o] : across[a])
        {
          const Point at = image[a] + o;
          if (!seen[b])
          {
            seen[b]  = 1;
            image[b] = at;
            stack.push_back(b);
          }
          else if ((image[b] - at).norm() > 1e-6 * topo.box.width)
          {
            const unsigned k = clusters.cluster_of[a];
            std::ostringstream m;
            m << "the RVE has locked: grain " << clusters.first_grain[k] << " (cluster of "
              << clusters.size[k]
              << " grains) is bridged to its own periodic image: a rigid cluster spanning the "
                 "periodic cell cannot follow the macroscopic strain rate";
            throw LockedError(m.str());
          }
        }
      }
    }

    // The macro scale feeds the largest liquid network (the datum of the
    // periodic pressure); isolated pockets exchange nothing.
    std::vector<unsigned> count(topo.n_vertices(), 0);
    macro_root = invalid_index;
    for (unsigned v = 0; v < topo.n_vertices(); ++v)
      if (sealed_root[v] != invalid_index &&
          (++count[sealed_root[v]] > (macro_root == invalid_index ? 0 : count[macro_root])))
        macro_root = sealed_root[v];
  }

  void
  NetworkSystem::macro_weights(const NetworkState &state, const BoundaryConditions &conditions)
  {
    const unsigned n_vertices = topo.n_vertices();
    macro_weight.assign(n_vertices, 0);
    if (macro_root == invalid_index)
      return;
    const auto fed = [&](const unsigned v)
    { return is_liquid_vertex[v] && !is_pore_vertex[v] && sealed_root[v] == macro_root; };
    if (conditions.macro.supply == SupplyRule::per_vertex)
    {
      for (unsigned v = 0; v < n_vertices; ++v)
        if (fed(v))
          macro_weight[v] = 1;
    }
    else
      for (const unsigned c : liquid_channels)
      {
        // Half of the film's liquid h (L_a + L_b) to each end.
        const double h    = channel_geometry(topo, solid, solid_faces_, state, c).h;
        const double area = 0.5 * h *
                            (solid_faces_.channel[c][0].length() +
                             solid_faces_.channel[c][1].length());
        for (const unsigned v : topo.channels[c].vertices)
          if (fed(v))
            macro_weight[v] += area;
      }
    double total = 0;
    for (const double w : macro_weight)
      total += w;
    if (total > 0)
      for (double &w : macro_weight)
        w /= total;
  }

  void
  NetworkSystem::macro_offset(const NetworkState &state,
                              const std::size_t e,
                              const Eigen::Matrix2d &D,
                              const Eigen::Matrix<double, 6, 6> &K,
                              Eigen::Matrix<double, 6, 1> &offset) const
  {
    const Channel &c        = topo.channels[element_channels[e]];
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + state.displacement_gradient;
    const Eigen::Matrix2d L = D * F;
    if (c.offset.squaredNorm() != 0)
    {
      // Grain b is seen across a periodic side: its image moves at V_b + D F o.
      const Point image = L * c.offset;
      offset += K.col(4) * image.x() + K.col(5) * image.y();
    }
    for (unsigned r = 0; r < 2; ++r)
    {
      // Vertex r's mass balance in its own (wrapped) frame, where both grains
      // are seen shifted by -F t: the fluxes change by the sweep times -D F t.
      const Point t =
          lattice_vector(topo.box, c.end_points[r] - topo.vertices[c.vertices[r]].position);
      if (t.squaredNorm() == 0)
        continue;
      const Point sweep(K(r, 2) + K(r, 4), K(r, 3) + K(r, 5));
      offset[r] -= sweep.dot(L * t);
    }
  }

  NetworkSystem::MacroMoments
  NetworkSystem::macro_moments(const NetworkState &state,
                               const BoundaryConditions &conditions,
                               const Eigen::Matrix2d &D,
                               const Eigen::VectorXd &value) const
  {
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + state.displacement_gradient;
    MacroMoments m;
    Eigen::Matrix<double, 6, 6> K;
    Eigen::Matrix<double, 6, 1> ignored, u, unit;
    unit << 1, 1, 0, 0, 0, 0;
    for (std::size_t e = 0; e < element_channels.size(); ++e)
    {
      element(state, conditions, {}, e, K, ignored);
      const Channel &c = topo.channels[element_channels[e]];
      const Point o    = F * c.offset;
      for (unsigned r = 0; r < 6; ++r)
        u[r] = value[element_unknowns[e][r]];
      const Point image = D * o;
      u[4] += image.x();
      u[5] += image.y();
      const Eigen::Matrix<double, 6, 1> w = K * u, w1 = K * unit;
      m.moment += Point(w[4], w[5]) * o.transpose();
      m.unit_moment += Point(w1[4], w1[5]) * o.transpose();
      for (unsigned r = 0; r < 2; ++r)
      {
        const Point t =
            F * lattice_vector(topo.box, c.end_points[r] - topo.vertices[c.vertices[r]].position);
        const Point sweep(K(r, 2) + K(r, 4), K(r, 3) + K(r, 5));
        m.moment += u[r] * sweep * t.transpose();
        m.unit_moment += sweep * t.transpose();
      }
      if (e < liquid_channels.size())
        m.dissipation += u.dot(w);
    }
    return m;
  }

  void
  NetworkSystem::macro_balances(const NetworkState &state,
                                const BoundaryConditions &conditions,
                                NetworkSolution &solution)
  {
    const unsigned n_vertices = topo.n_vertices();
    const MacroLoad &load     = conditions.macro;
    const Eigen::VectorXd &value = work.value;
    // The gauge of the solve pins one vertex; the mean pressure (the
    // supply's weights) is the macroscopic one.
    double mean = 0;
    for (unsigned v = 0; v < n_vertices; ++v)
      mean += macro_weight[v] * value[v];
    const MacroMoments m  = macro_moments(state, conditions, load.strain_rate, value);
    const double area     = deformed_area(topo.box, state.displacement_gradient);
    const Eigen::Matrix2d moment = m.moment - mean * m.unit_moment;
    MacroAverages &a             = solution.macro;
    a.area                       = area;
    a.effective_stress           = 0.5 * (moment + moment.transpose()) / area;
    a.mean_pressure              = load.feeding == MacroFeeding::drained
                                       ? load.pressure
                                       : load.pressure + 0.5 * a.effective_stress.trace();
    a.stress        = a.effective_stress - a.mean_pressure * Eigen::Matrix2d::Identity();
    a.dissipation   = m.dissipation / area;
    a.contour_error = (m.unit_moment + area * Eigen::Matrix2d::Identity()).norm() / area;
    solution.dissipation = m.dissipation;

    // Pressures and forces in the macroscopic gauge.
    const double shift = a.mean_pressure - conditions.reference_pressure - mean;
    for (unsigned v = 0; v < n_vertices; ++v)
      if (is_liquid_vertex[v])
        solution.vertex_pressure[v] += shift;
    for (const unsigned c : liquid_channels)
    {
      const Channel &ch = topo.channels[c];
      solution.channel_force[c][0] += shift * solid_faces_.channel[c][0].length() * ch.normal;
      solution.channel_force[c][1] -= shift * solid_faces_.channel[c][1].length() * ch.normal;
    }

    // The pinned cluster carries no net force when the cell is in balance.
    const unsigned pinned = n_vertices + 2 * clusters.cluster_of[0];
    for (unsigned d = 0; d < 2; ++d)
      if (work.magnitude[pinned + d] > 0)
        solution.force_imbalance =
            std::max(solution.force_imbalance,
                     std::abs(work.total[pinned + d]) / work.magnitude[pinned + d]);
  }

  Eigen::Matrix3d
  NetworkSystem::macro_tangent(const NetworkState &state, const BoundaryConditions &conditions)
  {
    if (!conditions.macro.active || topo.boundary != BoundaryKind::periodic ||
        conditions.fix_all_grains)
      throw std::invalid_argument(
          "NetworkSystem::macro_tangent: needs a periodic RVE under a macroscopic load");
    if (row_of.empty())
      throw std::logic_error("NetworkSystem::macro_tangent: call solve() first");
    const bool drained        = conditions.macro.feeding == MacroFeeding::drained;
    const unsigned n_vertices = topo.n_vertices();
    const bool symmetric      = parameters.solver.symmetry == MatrixSymmetry::symmetric_indefinite;
    const double area         = deformed_area(topo.box, state.displacement_gradient);
    // Unit loads: e_xx, e_yy, and D_xy = 1/2 (unit 2 D_xy); undrained, their
    // deviatoric parts diag(1/2, -1/2) and the shear.
    std::array<Eigen::Matrix2d, 3> basis;
    basis[0] << 1, 0, 0, 0;
    basis[1] << 0, 0, 0, 1;
    basis[2] << 0, 0.5, 0.5, 0;
    if (!drained)
      basis[0] << 0.5, 0, 0, -0.5;
    const unsigned n_cases = drained ? 3 : 2;
    std::array<Eigen::VectorXd, 3> rhs;
    std::array<unsigned, 3> which = { { 0, 1, 2 } };
    if (!drained)
      which = { { 0, 2, 2 } };
    for (unsigned k = 0; k < n_cases; ++k)
      rhs[k].setZero(n_rows);
    Eigen::Matrix<double, 6, 6> K;
    Eigen::Matrix<double, 6, 1> ignored, offset;
    for (std::size_t e = 0; e < element_channels.size(); ++e)
    {
      element(state, conditions, {}, e, K, ignored);
      for (unsigned k = 0; k < n_cases; ++k)
      {
        offset.setZero();
        macro_offset(state, e, basis[which[k]], K, offset);
        for (unsigned r = 0; r < 6; ++r)
        {
          const int R = row_of[element_unknowns[e][r]];
          if (R >= 0)
            rhs[k][R] -= ((symmetric && r < 2) ? -1. : 1.) * offset[r];
        }
      }
    }
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    NetworkSolution refinement;
    Eigen::VectorXd x, value;
    for (unsigned k = 0; k < n_cases; ++k)
    {
      const Eigen::Matrix2d &D = basis[which[k]];
      if (drained && D.trace() != 0)
        for (unsigned v = 0; v < n_vertices; ++v)
          if (row_of[v] >= 0)
            rhs[k][row_of[v]] += (symmetric ? -1. : 1.) * macro_weight[v] * D.trace() * area;
      rhs[k].array() *= work.scale.array();
      if (n_rows > 0)
      {
        solver.solve(rhs[k], x);
        refine(rhs[k], x, refinement);
        x.array() *= work.scale.array();
      }
      value.setZero(n_vertices + 2 * clusters.n_clusters());
      for (unsigned u = 0; u < static_cast<unsigned>(value.size()); ++u)
        if (row_of[u] >= 0 && !(parameters.constraints == ConstraintMethod::penalty && is_imposed[u]))
          value[u] = x[row_of[u]];
      double mean = 0;
      for (unsigned v = 0; v < n_vertices; ++v)
        mean += macro_weight[v] * value[v];
      const MacroMoments m = macro_moments(state, conditions, D, value);
      const Eigen::Matrix2d moment = m.moment - mean * m.unit_moment;
      T.col(k) = voigt(moment) / area;
    }
    if (!drained)
    {
      T.col(2) = T.col(1);
      T.col(1) = -T.col(0);
      // The rows as well: the deviatoric response to dev D. The mean of
      // sigma' is the liquid pressure's (P fixes the total pressure), so the
      // full rows are no tangent of a potential (asymmetric by 0.45 after
      // 2 s), while the deviatoric part is symmetric: it is d sigma / d e at
      // fixed P (sigma = dev sigma' - P I undrained).
      for (unsigned c = 0; c < 3; ++c)
      {
        const double deviatoric = 0.5 * (T(0, c) - T(1, c));
        T(0, c)                 = deviatoric;
        T(1, c)                 = -deviatoric;
      }
    }
    return T;
  }
} // namespace hottear::micro
