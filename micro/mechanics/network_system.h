#pragma once

#include <micro/channel/boundary_film.h>
#include <micro/channel/channel_element.h>
#include <micro/mechanics/boundary_conditions.h>
#include <micro/solid/solid_state.h>
#include <micro/solver/sparse_solver.h>
#include <micro/topology/topology.h>

#include <Eigen/SparseCore>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hottear::micro
{
  /**
   * The mechanical state of a grain network: how far each grain has moved
   * from its nucleus and which channels have closed into solid bridges.
   * Grains only translate (spec section 3), so a channel's faces keep their
   * directions and its geometry follows from the two displacements.
   */
  struct NetworkState
  {
    /** Displacement of every grain from its reference position, metres. */
    std::vector<Point> displacement;
    /** Per channel: closed into a solid bridge (permanent; merges the two grains' clusters). */
    std::vector<char> bridged;
    /**
     * Per channel: holds a pore (cavitated; permanent). A pore channel
     * carries no liquid (it no longer feeds), its gas pushes both faces at
     * the pore pressure, and its two vertices are held at that pressure.
     * Empty: no pores.
     */
    std::vector<char> pore;
    /**
     * Per channel: the pressure of its pore, Pa (where pore is set): the
     * cavitation pressure p_gas - I/h at nucleation, then fixed. (A
     * pressure following -I/h of the widening pore would rise as it
     * opens and inflate it without bound: measured, grains at 2 m/s within
     * 10^-6 strain.)
     */
    std::vector<double> pore_pressure;
    /** Macroscopic displacement gradient of periodic RVEs (unused for box RVEs). */
    Eigen::Matrix2d displacement_gradient = Eigen::Matrix2d::Zero();
  };

  /** Area det(I + G) A_0 of a periodic cell of reference box @p box under the displacement gradient @p G, m^2. */
  inline double
  deformed_area(const Box &box, const Eigen::Matrix2d &G)
  {
    return box.area() * ((1 + G(0, 0)) * (1 + G(1, 1)) - G(0, 1) * G(1, 0));
  }

  /** A network at rest in its reference configuration, with no bridges. */
  NetworkState
  reference_state(const Topology &topology);

  /**
   * The frame of the fluxes a channel draws from its end vertices
   * (docs/theory.md section 6, "Frame of the fluxes").
   */
  enum class FluxFrame
  {
    /**
     * Relative to the junctions: every vertex region moves with its grains,
     * and its mass balance counts the motion of all its sides, the solid
     * ones (bridges, the sides of the RVE, the open mouths of free sides)
     * included. A uniform velocity added to every grain changes nothing.
     */
    junctions,
    /**
     * The source's element alone (its eqs. 23-24): fluxes in the reference
     * frame, solid sides of the vertex regions not counted. Kept to
     * reproduce the paper; not Galilean invariant.
     */
    reference
  };

  /** Liquid film data and the grain material the mechanics needs. */
  struct MechanicsParameters
  {
    ChannelMaterial material;
    /** Interaction distance d: a film whose half-width reaches d/2 closes into a bridge, m. */
    double coalescence_distance = 5e-9;
    /** Impregnation factor I = gamma_gs - gamma_sl: cavitation pressure p_c = -I/h, J/m^2. */
    double impregnation_factor = 1.0;
    /**
     * Pressure of the gas in a pore, Pa (0: vacuum or a negligible hydrogen
     * partial pressure). The liquid at a pore's meniscus, across a film of
     * half-width h, is at pore_gas_pressure - I/h: the pore pressure.
     */
    double pore_gas_pressure     = 0;
    ConstraintMethod constraints = ConstraintMethod::elimination;
    /** Frame of the vertex fluxes (junctions: invariant, the default; reference: the source's). */
    FluxFrame flux_frame = FluxFrame::junctions;
    /** Penalty factor (relative to the row's diagonal) for ConstraintMethod::penalty. */
    double penalty_factor = 1e14;
    /**
     * Iterative refinement after each solve: while the componentwise
     * backward error of the scaled system exceeds refinement_target, at most
     * max_refinement_steps corrections with the kept factorization (0: none).
     */
    unsigned max_refinement_steps = 4;
    double refinement_target      = 1e-14;
    SolverSettings solver;
  };

  /** Current geometry of one channel. */
  struct ChannelGeometry
  {
    /** Half-width h after the relative normal displacement, m. */
    double h = 0;
    ChannelOverlap overlap;
    /** Relative displacement of grain b with respect to a (global frame), m. */
    Point relative_displacement = Point::Zero();
  };

  /**
   * h = H (1 - sqrt g) + (Delta . n) / 2 and the overlap of the solid faces
   * @p faces after Delta . t, with Delta = u_b - u_a (+ the macroscopic part
   * across periodic sides).
   */
  /** The cavitation (and pore) pressure of a film of half-width @p h: p_gas - I/h, Pa. */
  double
  cavitation_pressure(const MechanicsParameters &parameters, double h);

  /** Is channel @p c a pore in @p state? */
  inline bool
  is_pore(const NetworkState &state, const unsigned c)
  {
    return !state.pore.empty() && state.pore[c] != 0;
  }

  ChannelGeometry
  channel_geometry(const Topology &topology,
                   const SolidState &solid,
                   const SolidFaces &faces,
                   const NetworkState &state,
                   unsigned channel);

  /**
   * Grains bridged by solid channels form rigid clusters. cluster_of[g] is
   * the cluster of grain g; clusters are numbered by their smallest grain.
   */
  struct Clusters
  {
    std::vector<unsigned> cluster_of;
    /** Smallest grain of each cluster. */
    std::vector<unsigned> first_grain;
    /** Number of grains in each cluster. */
    std::vector<unsigned> size;

    unsigned
    n_clusters() const
    {
      return static_cast<unsigned>(first_grain.size());
    }
  };

  Clusters
  find_clusters(const Topology &topology, const NetworkState &state);

  /**
   * The imposed motion cannot be followed any more: a rigid cluster carries
   * two different imposed velocities (it spans the RVE between constrained
   * sides), or grains moved so far that the channel list no longer holds.
   */
  class LockedError : public std::runtime_error
  {
  public:
    explicit LockedError(const std::string &message) : std::runtime_error(message) {}
  };

  /**
   * The linear system could not be solved: a singular network (a free
   * grain, a liquid pocket without pressure reference) or a solver failure.
   * The message names the grain or vertex and, when set, the step.
   */
  class MechanicsError : public std::runtime_error
  {
  public:
    explicit MechanicsError(const std::string &message) : std::runtime_error(message) {}
  };

  /**
   * The averages of a periodic RVE under a macroscopic load
   * (BoundaryConditions::macro; docs/theory.md section 11), tension positive.
   */
  struct MacroAverages
  {
    /** Terzaghi effective stress sigma' = sigma + P I (symmetric), Pa. */
    Eigen::Matrix2d effective_stress = Eigen::Matrix2d::Zero();
    /** Total stress sigma, work-conjugate to D, Pa. */
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();
    /** Mean liquid pressure (the supply weights), Pa: P drained, a result undrained. */
    double mean_pressure = 0;
    /** Liquid drawn from the macro scale, m^2/s per unit depth (tr(D) A drained, 0 undrained). */
    double liquid_supply = 0;
    /** Dissipation per unit area U^T S U / A, W/m^2 (Hill-Mandel: sigma' : D). */
    double dissipation = 0;
    /** Current area of the periodic cell det(I + G) A_0, m^2. */
    double area = 0;
    /**
     * |M_1 + A I| / A, with M_1 the moment a uniform unit pressure gives: how
     * well the discrete contours close (a uniform pressure adds -p I exactly when 0).
     */
    double contour_error = 0;
  };

  /** Everything one solve yields (SI units, global frame). */
  struct NetworkSolution
  {
    /** Velocity of every grain (its cluster's), m/s. */
    std::vector<Point> grain_velocity;
    /** Liquid pressure at every vertex, Pa; vertices with no liquid channel hold
     * reference_pressure. */
    std::vector<double> vertex_pressure;
    /** Per vertex: is it a pressure node (at least one liquid channel)? */
    std::vector<char> vertex_is_liquid;
    /** Liquid supplied to each vertex from outside (imposed-pressure vertices), m^2/s per unit
     * depth. */
    std::vector<double> vertex_supply;
    /**
     * Per channel: fluxes drawn from its vertices i and j (zero for bridges),
     * m^2/s; in the junction frame relative to the motion of each vertex.
     */
    std::vector<std::array<double, 2>> channel_flux;
    /** Per boundary face: flux along its film from its vertex 0 to vertex 1 (zero without film),
     * m^2/s. */
    std::vector<double> face_flux;
    /** Per channel: forces of grains a and b on the liquid, global frame, N/m. */
    std::vector<std::array<Point, 2>> channel_force;
    /** Per channel: current half-width h, m. */
    std::vector<double> channel_half_width;
    /** Force the constraints apply to each cluster (zero where nothing is imposed), N/m. */
    std::vector<Point> cluster_reaction;
    /**
     * Per side: sum of the constraint forces' normal-to-side global component
     * (X for left/right, Y for bottom/top) on the clusters constrained there, N/m.
     */
    std::array<double, 4> side_reaction = { { 0, 0, 0, 0 } };
    /**
     * Per side: the same component of the force the side exerts on the
     * liquid beside it (the boundary films and, in the junction frame, the
     * gaps between the faces' ends), N/m. The total force applied through a
     * constrained side is side_reaction + side_liquid_force.
     */
    std::array<double, 4> side_liquid_force = { { 0, 0, 0, 0 } };
    /**
     * Per constrained side: the length a uniform pressure acts on through
     * it, m: its boundary faces and (junction frame) the gaps between their
     * ends. A uniform pressure p puts -p times this length (along the
     * outward normal) into side_reaction + side_liquid_force.
     */
    std::array<double, 4> side_length = { { 0, 0, 0, 0 } };
    /** Dissipation U^T S U over all channels, W/m. */
    double dissipation = 0;
    /**
     * Largest relative imbalance of mass over free vertices and the pinned
     * roots of sealed pockets (the pocket's volume rate), and of force over
     * free clusters.
     */
    double mass_imbalance  = 0;
    double force_imbalance = 0;
    /** The vertex of mass_imbalance (invalid_index when it is 0). */
    unsigned worst_mass_vertex = invalid_index;
    /** Per vertex: the root of its sealed pocket (invalid_index elsewhere). */
    std::vector<unsigned> sealed_root;
    /**
     * Per vertex: at the pinned root of a sealed pocket, the liquid the
     * pocket would need supplied to stay full (its volume rate, m^2/s per
     * unit depth; > 0 when it grows, which no finite pressure of its
     * liquid prevents); 0 elsewhere.
     */
    std::vector<double> sealed_supply;
    /**
     * The vertex pinned as the periodic pressure datum (invalid_index
     * elsewhere). Its balance, like a sealed pocket root's, is the sum of
     * its network's balances, measured against their summed magnitudes.
     */
    unsigned datum_vertex = invalid_index;
    /** Backward error of the linear solve. */
    double backward_error = 0;
    /**
     * Componentwise (Oettli-Prager) backward error of the scaled system
     * after iterative refinement, and before it; refinement steps taken.
     */
    double componentwise_backward_error         = 0;
    double initial_componentwise_backward_error = 0;
    unsigned refinement_steps                   = 0;
    /** Liquid pockets with no pressure reference and no effect on the grains (pinned). */
    unsigned n_sealed_pockets = 0;
    /**
     * Liquid the pores push into the network through the vertices they
     * hold at their pressure (the gas takes its place), m^2/s per unit
     * depth; the pores' area grows by this plus the opening of their own
     * channels. Not part of vertex_supply.
     */
    double pore_supply = 0;
    /**
     * Junction frame: the rate at which the vertex regions grow, m^2/s per
     * unit depth. They move with their grains, so their area changes with
     * the grains' relative motion; the sum of the sweeps of the open sides
     * (the sides of the RVE, the mouths of free sides) is that rate (for
     * faces of equal length). The channels' liquid area sum 2 h L then
     * changes by what is supplied minus this. Zero in the reference frame.
     */
    double vertex_region_rate = 0;
    /** Periodic RVE under a macroscopic load: stresses, supply, dissipation (else zero). */
    MacroAverages macro;
  };

  /**
   * The linear system of a grain network (spec section 4): one pressure
   * per liquid vertex, two velocities per rigid cluster; mass balance at
   * every vertex, force balance on every cluster. Assembles the channel
   * elements rotated to the global frame into a sparse matrix whose
   * pattern is kept while the clusters do not change, scales it
   * symmetrically to unit diagonal (the nondimensional form), and solves
   * it with a SparseSolver that keeps its analysis.
   */
  class NetworkSystem
  {
  public:
    NetworkSystem(const Topology &topology,
                  const SolidState &solid,
                  const MechanicsParameters &parameters);

    /**
     * Solves for the velocities and pressures of @p state under @p conditions,
     * with shrinkage velocities beta v* of the faces of each channel
     * (@p shrinkage_velocity per channel, empty for none). Throws LockedError,
     * MechanicsError.
     */
    NetworkSolution
    solve(const NetworkState &state,
          const BoundaryConditions &conditions,
          const std::vector<double> &shrinkage_velocity = {});

    /**
     * The same, into @p solution, reusing its storage: a time loop that
     * keeps one NetworkSolution allocates nothing per step (at 200k grains
     * a fresh solution is 47 MB of new pages, 0.3 s of page faults per
     * step on this machine). On a throw, @p solution is unspecified.
     */
    void
    solve(const NetworkState &state,
          const BoundaryConditions &conditions,
          const std::vector<double> &shrinkage_velocity,
          NetworkSolution &solution);

    /**
     * Periodic RVE under a macroscopic load: the tangent d sigma' / d [D_xx,
     * D_yy, 2 D_xy] (Voigt, Pa s) at the geometry of the last solve(), from
     * three more right-hand sides on its factorization (the response is
     * linear in D at fixed geometry). Call right after solve() with the same
     * @p state and @p conditions. Undrained: the deviatoric response
     * (T [1, 1, 0] = 0).
     */
    Eigen::Matrix3d
    macro_tangent(const NetworkState &state, const BoundaryConditions &conditions);

    /** Statistics of the underlying sparse solver. */
    const SolverStatistics &
    solver_statistics() const;

    /**
     * Forgets the layout and the solver's pivot sequence: the next solve
     * is computed as by a new NetworkSystem (SparseSolver::forget_factorization;
     * what StepEngine's snapshot and restore need to repeat a step bitwise).
     */
    void
    forget_history()
    {
      layout_stale = true;
      solver.forget_factorization();
    }

    /** Seconds spent outside the solver (geometry, assembly, scaling, checks) so far. */
    double
    assembly_seconds() const
    {
      return assembly_time;
    }

    /** Seconds outside the solver by phase, cumulative. */
    struct PhaseTimes
    {
      /** Clusters, unknowns, pattern and element slots (only when bridges or constraints change).
       */
      double layout = 0;
      /** Geometry, element matrices rotated to the global frame, their scatter, boundary films. */
      double elements = 0;
      /** Checks, penalty, diagonal scaling. */
      double scaling = 0;
      /** Fluxes, forces, reactions and balances after the solve (element matrices computed again).
       */
      double balances = 0;
    };
    const PhaseTimes &
    phase_times() const
    {
      return phases;
    }

    /** Number of rows of the last system. */
    unsigned
    n_unknowns() const
    {
      return n_rows;
    }

    /** The last scaled matrix (for tests and diagnostics). */
    const Eigen::SparseMatrix<double> &
    scaled_matrix() const
    {
      return matrix;
    }

    const Topology &
    topology() const
    {
      return topo;
    }

    /** The solid fractions in use. */
    const SolidState &
    solid_state() const
    {
      return solid;
    }

    /**
     * New solid fractions (a solidifying RVE): the faces are recomputed and
     * the next solve rebuilds the layout (the boundary films, liquid
     * vertices and sealed pockets follow from the solid: a vertex whose last
     * film solidified leaves the system).
     */
    void
    set_solid_state(const SolidState &new_solid);

    /** The solid faces the elements use (from the solid state). */
    const SolidFaces &
    faces() const
    {
      return solid_faces_;
    }

  private:
    struct Layout;
    void
    build_layout(const NetworkState &state, const BoundaryConditions &conditions);

    /**
     * rhs - A x of the scaled matrix into @p residual; returns the
     * componentwise backward error max_i |r_i| / (|A||x| + |b|)_i.
     */
    double
    componentwise_residual(const Eigen::VectorXd &rhs,
                           const Eigen::VectorXd &x,
                           Eigen::VectorXd &residual);

    /** Iterative refinement of the scaled solution @p x (MechanicsParameters::refinement_target). */
    void
    refine(const Eigen::VectorXd &rhs, Eigen::VectorXd &x, NetworkSolution &solution);

    /**
     * The element matrix @p K of liquid channel @p e rotated to the global
     * frame and its known offset (shrinkage, mean pressure gradient);
     * returns the half-width. Throws MechanicsError if the film closed through.
     */
    double
    element(const NetworkState &state,
            const BoundaryConditions &conditions,
            const std::vector<double> &shrinkage_velocity,
            std::size_t e,
            Eigen::Matrix<double, 6, 6> &K,
            Eigen::Matrix<double, 6, 1> &offset) const;

    /** Periodic macroscopic load (network_periodic.cc): the moments one solution gives. */
    struct MacroMoments
    {
      /** sum F_b (x) o + sum p sweep (x) t over the elements, with the pressures in the gauge, N/m * m. */
      Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
      /** The same for a uniform unit pressure and no motion. */
      Eigen::Matrix2d unit_moment = Eigen::Matrix2d::Zero();
      /** U^T S U over the elements, W/m. */
      double dissipation = 0;
    };
    /** Layout: pins grain 0's cluster (the free translation), finds the fed component. */
    void
    macro_layout(const NetworkState &state);
    /** The supply weights of the liquid vertices (sum 1) at @p state. */
    void
    macro_weights(const NetworkState &state, const BoundaryConditions &conditions);
    /**
     * The known part that @p D adds to element @p e: grain b's image moves by
     * D F o, and each mass row is taken in its vertex's frame (D F t).
     */
    void
    macro_offset(const NetworkState &state,
                 std::size_t e,
                 const Eigen::Matrix2d &D,
                 const Eigen::Matrix<double, 6, 6> &K,
                 Eigen::Matrix<double, 6, 1> &offset) const;
    /** Moments of the extended solution @p value (pressures in the solve's gauge) under @p D. */
    MacroMoments
    macro_moments(const NetworkState &state,
                  const BoundaryConditions &conditions,
                  const Eigen::Matrix2d &D,
                  const Eigen::VectorXd &value) const;
    /** After the solve: the mean-pressure gauge, the stresses, the dissipation. */
    void
    macro_balances(const NetworkState &state,
                   const BoundaryConditions &conditions,
                   NetworkSolution &solution);
    /** Per vertex: supply weight (drained macroscopic load). */
    std::vector<double> macro_weight;
    /** The root of the liquid component the macro scale feeds (invalid_index: none). */
    unsigned macro_root = invalid_index;

    /** The film of boundary face @p f (its half-width, length and frame). */
    BoundaryFilm
    film_of(unsigned f) const;

    /**
     * Junction frame, assembly: the open rest of every vertex region (minus
     * work.closure) moves with the side it lies on (its imposed normal
     * velocity, a known term) or with the vertex's grains (their mean
     * velocity, with the vertex pressure pushing them back and the side's
     * outside pressure on an open mouth, into @p applied and @p rhs).
     * @p scatter adds one matrix term (row unknown, column unknown, slot, value).
     */
    void
    junction_terms(const BoundaryConditions &conditions,
                   double reference,
                   Eigen::VectorXd &applied,
                   Eigen::VectorXd &rhs,
                   const std::function<void(unsigned, unsigned, int, double)> &scatter);

    /** Junction frame, after the solve: the same terms into the balances and the side forces. */
    void
    junction_balances(const BoundaryConditions &conditions,
                      double reference,
                      const Eigen::VectorXd &value,
                      const std::vector<Point> &junction_velocity,
                      NetworkSolution &solution);

    /** The network (not copied: it must outlive this object). */
    const Topology &topo;
    /** A copy of the solid fractions, and the solid faces they give. */
    SolidState solid;
    SolidFaces solid_faces_;
    MechanicsParameters parameters;
    SparseSolver solver;

    /** Extended unknowns: pressures of all vertices, then 2 velocities per cluster. */
    Clusters clusters;
    std::vector<char> bridged_in_layout;
    std::vector<char> pores_in_layout;
    /** Liquid vertices held at the pressure of a pore they touch. */
    std::vector<char> is_pore_vertex;
    /** Channels holding a pore (from the layout's state). */
    std::vector<unsigned> pore_channels;
    bool layout_fix_all_grains = false;
    /** The solid changed since the layout was built (set_solid_state). */
    bool layout_stale = false;
    std::vector<int> row_of;      ///< extended -> matrix row, -1 when imposed
    std::vector<char> is_imposed; ///< extended unknown imposed (value known)
    std::vector<char> is_liquid_vertex;
    std::vector<unsigned> liquid_channels;
    /**
     * Channels assembled as elements: liquid_channels, then (junction
     * frame) the bridges touching a liquid vertex, which keep only their
     * pressure-velocity coupling (the motion of their end sections).
     */
    std::vector<unsigned> element_channels;
    /** Boundary faces carrying a film along a symmetry plane (a half channel). */
    std::vector<unsigned> boundary_films;
    /** Per boundary face: does it carry a film? */
    std::vector<char> face_has_film;
    /** Per film: 4 x 4 slots over (P_0, P_1, V_X, V_Y of its grain's cluster). */
    std::vector<std::array<int, 16>> film_slots;
    /** Per film: its 4 extended unknowns. */
    std::vector<std::array<unsigned, 4>> film_unknowns;
    /**
     * Junction frame: per liquid vertex (CSR by junction_start) the clusters
     * whose mean velocity is the vertex's, their weights and the slots of
     * (P_v, V_kX), (P_v, V_kY), (V_kX, P_v), (V_kY, P_v).
     */
    std::vector<unsigned> junction_start, junction_cluster;
    std::vector<double> junction_weight;
    std::vector<std::array<int, 4>> junction_slots;
    std::vector<int> imposing_side; ///< per extended velocity unknown: side imposing it, or -1
    unsigned n_rows   = 0;
    unsigned n_sealed = 0;
    /** The periodic network's pressure datum (invalid_index unless periodic and pinned). */
    unsigned datum_vertex = invalid_index;
    std::vector<char> sealed_vertex;
    /** Per vertex: the smallest vertex of its sealed pocket, invalid_index outside sealed pockets.
     */
    std::vector<unsigned> sealed_root;
    Eigen::SparseMatrix<double> matrix;
    /** Per liquid channel, 36 positions in matrix.valuePtr() (-1 where row or column is imposed).
     */
    std::vector<std::array<int, 36>> slots;
    /** Per liquid channel: its 6 extended unknowns. */
    std::vector<std::array<unsigned, 6>> element_unknowns;
    /** Per row, position of its diagonal. */
    std::vector<int> diagonal_slot;
    std::vector<unsigned> layout_signature;
    /** Per-solve vectors kept between solves (no allocation, no page faults per step). */
    struct Workspace
    {
      Eigen::VectorXd known, applied, rhs, scale, x, value, total, magnitude;
      /** Per vertex: sum of the sweep vectors of the elements' end sections (junction frame). */
      std::vector<Point> closure;
      /** Per vertex: the unclosed rest moving with the side (wall) and with the junction. */
      std::vector<Point> wall_sweep, junction_sweep, junction_velocity;
      std::vector<double> film_conductance, pocket_supply;
      std::vector<char> pore_assigned;
      /** Iterative refinement: residuals, correction, trial iterate, |A||x| + |b|. */
      Eigen::VectorXd residual, correction, candidate, candidate_residual, refinement_magnitude;
    } work;
    double assembly_time = 0;
    PhaseTimes phases;
  };
} // namespace hottear::micro
