// The frame of the fluxes, the liquid on the constrained sides and the
// stresses (issue 12, items 1-3): Galilean invariance, the external forces
// summing to zero, Terzaghi's total and effective stresses, and the stress
// as the work-conjugate of the pull.

#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>

using namespace hottear::micro;

namespace
{
  TensionParameters
  tension(const bool feeding, const double pressure = 0)
  {
    TensionParameters t;
    t.ideal_feeding = feeding;
    t.pressure      = pressure;
    return t;
  }

  /** Largest |a - b| over the liquid vertices, and the largest |a - p_ref|. */
  std::pair<double, double>
  pressure_difference(const NetworkSolution &a, const NetworkSolution &b, const double p_ref)
  {
    double difference = 0, size = 0;
    for (std::size_t v = 0; v < a.vertex_pressure.size(); ++v)
      if (a.vertex_is_liquid[v])
      {
        difference = std::max(difference, std::abs(a.vertex_pressure[v] - b.vertex_pressure[v]));
        size       = std::max(size, std::abs(a.vertex_pressure[v] - p_ref));
      }
    return { difference, size };
  }

  /** The total force applied through side @p s (grains and liquid), N/m. */
  double
  through(const NetworkSolution &s, const Side side)
  {
    const unsigned k = static_cast<unsigned>(side);
    return s.side_reaction[k] + s.side_liquid_force[k];
  }

  /** Every channel's fluxes, largest difference and largest value. */
  std::pair<double, double>
  flux_difference(const NetworkSolution &a, const NetworkSolution &b)
  {
    double difference = 0, size = 0;
    for (std::size_t c = 0; c < a.channel_flux.size(); ++c)
      for (unsigned r = 0; r < 2; ++r)
      {
        difference = std::max(difference, std::abs(a.channel_flux[c][r] - b.channel_flux[c][r]));
        size       = std::max(size, std::abs(a.channel_flux[c][r]));
      }
    for (std::size_t f = 0; f < a.face_flux.size(); ++f)
    {
      difference = std::max(difference, std::abs(a.face_flux[f] - b.face_flux[f]));
      size       = std::max(size, std::abs(a.face_flux[f]));
    }
    return { difference, size };
  }

  /** A state a little strained and slid, with a few bridges (not at rest, not symmetric). */
  NetworkState
  strained_state(const Topology &topology)
  {
    NetworkState state = reference_state(topology);
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const Point x         = topology.grains[g].nucleus;
      state.displacement[g] = Point(2e-3 * x.x() + 1e-8 * std::sin(1e5 * x.y()),
                                    -5e-4 * x.y() + 1e-8 * std::cos(1e5 * x.x()));
    }
    // The constrained sides' grains keep their common normal displacement
    // (as in a run: the films along the sides keep their width).
    for (const BoundaryFace &f : topology.boundary_faces)
      if (f.side == Side::left)
        state.displacement[f.grain].x() = 0;
      else if (f.side == Side::right)
        state.displacement[f.grain].x() = 2e-3 * topology.box.width;
      else if (f.side == Side::bottom)
        state.displacement[f.grain].y() = 0;
    for (unsigned c = 0; c < topology.n_channels(); c += 23)
      state.bridged[c] = 1;
    return state;
  }
} // namespace

// Item 1: a uniform velocity added to every grain (to every imposed
// velocity) changes no pressure, flux or stress; in the reference frame of
// the source it does (measured there: the right reaction by 20 %).
TEST(Frame, UniformVelocityChangesNothingInTheJunctionFrame)
{
  const Topology topology = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  for (const bool feeding : { true, false })
    for (const bool strained : { false, true })
      for (const unsigned d : { 0u, 1u })
      {
        const NetworkState state = strained ? strained_state(topology) : reference_state(topology);
        // P_0 = 0: absolute pressures of the size of the viscous ones (no rounding of a large P_0).
        const TensionParameters t     = tension(feeding, 0);
        const BoundaryConditions base = tension_conditions(topology.box, t);
        const double V0          = t.strain_rate * topology.box.width; // the pull velocity itself
        BoundaryConditions moved = base;
        if (d == 0)
        {
          moved[Side::left].velocity += V0;
          moved[Side::right].velocity += V0;
        }
        else
          moved[Side::bottom].velocity += V0;
        for (const FluxFrame frame : { FluxFrame::junctions, FluxFrame::reference })
        {
          MechanicsParameters mechanics;
          mechanics.flux_frame = frame;
          NetworkSystem system(topology, solid, mechanics);
          const NetworkSolution a = system.solve(state, base);
          const NetworkSolution b = system.solve(state, moved);
          const auto [dp, p]      = pressure_difference(a, b, t.pressure);
          const auto [dq, q]      = flux_difference(a, b);
          const double sxx = through(a, Side::right), dsxx = through(b, Side::right) - sxx;
          const double dsyy = through(b, Side::bottom) - through(a, Side::bottom);
          double dv = 0, vmax = 0;
          for (unsigned g = 0; g < topology.n_grains(); ++g)
          {
            dv   = std::max(dv,
                          (b.grain_velocity[g] - a.grain_velocity[g] - V0 * Point::Unit(d)).norm());
            vmax = std::max(vmax, a.grain_velocity[g].norm());
          }
          SCOPED_TRACE(std::string(frame == FluxFrame::junctions ? "junctions" : "reference") +
                       (feeding ? ", fed" : ", not fed") + (strained ? ", strained" : ", at rest") +
                       (d == 0 ? ", V0 in X" : ", V0 in Y"));
          if (frame == FluxFrame::junctions)
          {
            EXPECT_LT(dp, 1e-12 * p);
            // Fluxes are differences of terms L V (the squeeze of two faces):
            // relative to the size of those terms, (L_a + L_b) max|V| (the
            // measure of the balances), not to their small difference.
            double faces = 0;
            for (const auto &f : system.faces().channel)
              faces = std::max(faces, f[0].length() + f[1].length());
            EXPECT_LT(dq, 1e-12 * (q + faces * vmax));
            EXPECT_LT(std::abs(dsxx), 1e-12 * std::abs(sxx));
            EXPECT_LT(std::abs(dsyy), 1e-12 * std::abs(sxx));
            EXPECT_LT(dv, 1e-12 * vmax);
            EXPECT_LT(b.mass_imbalance, 1e-10);
            EXPECT_LT(b.force_imbalance, 1e-10);
          }
          else if (!strained)
            EXPECT_GT(dp, 1e-2 * p) << "the source's frame is not Galilean invariant";
        }
      }
}

// Item 1: nothing outside pushes the RVE's contents but the sides, so the
// total forces through opposite sides balance and the bottom carries
// nothing when the top is not loaded.
TEST(Frame, ExternalForcesOnTheRveSumToZero)
{
  const Topology topology = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  for (const bool feeding : { true, false })
    for (const bool strained : { false, true })
    {
      NetworkSystem system(topology, solid, MechanicsParameters());
      const NetworkState state = strained ? strained_state(topology) : reference_state(topology);
      const NetworkSolution s =
          system.solve(state, tension_conditions(topology.box, tension(feeding)));
      const double right = through(s, Side::right);
      ASSERT_GT(right, 0);
      EXPECT_NEAR(through(s, Side::left), -right, 1e-12 * right);
      EXPECT_NEAR(through(s, Side::bottom), 0, 1e-12 * right);
    }
}

// Item 1: a liquid pocket inside a cluster moving as a rigid body has one
// pressure (the source's element gave it 2 h V^t / C1 across its film).
TEST(Frame, PocketInATranslatingClusterHasAUniformPressure)
{
  const Topology topology = hottear::micro::testing::random_box_rve(60, 3);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  NetworkState state      = reference_state(topology);
  unsigned pocket         = invalid_index;
  for (unsigned c = 0; c < topology.n_channels() && pocket == invalid_index; ++c)
    if (topology.vertices[topology.channels[c].vertices[0]].sides == 0 &&
        topology.vertices[topology.channels[c].vertices[1]].sides == 0)
      pocket = c;
  ASSERT_NE(pocket, invalid_index);
  for (unsigned c = 0; c < topology.n_channels(); ++c)
    for (const unsigned v : topology.channels[pocket].vertices)
      if (c != pocket &&
          (topology.channels[c].vertices[0] == v || topology.channels[c].vertices[1] == v))
        state.bridged[c] = 1;
  const auto &ends = topology.channels[pocket].vertices;
  for (const FluxFrame frame : { FluxFrame::junctions, FluxFrame::reference })
  {
    MechanicsParameters mechanics;
    mechanics.flux_frame = frame;
    NetworkSystem system(topology, solid, mechanics);
    BoundaryConditions c = tension_conditions(topology.box, tension(true, 1e4));
    c[Side::left].velocity += 3e-6;
    c[Side::right].velocity += 3e-6;
    const NetworkSolution s = system.solve(state, c);
    ASSERT_EQ(s.n_sealed_pockets, 1u);
    const double jump = s.vertex_pressure[ends[1]] - s.vertex_pressure[ends[0]];
    if (frame == FluxFrame::junctions)
    {
      EXPECT_EQ(s.vertex_pressure[ends[0]], s.vertex_pressure[ends[1]]);
      double flux = 0;
      for (const auto &q : s.channel_flux)
        flux = std::max(flux, std::abs(q[0]));
      EXPECT_LT(std::abs(s.channel_flux[pocket][0]), 1e-12 * flux);
    }
    else
      EXPECT_GT(std::abs(jump), 1e-3) << "the source's element drags liquid through the pocket";
  }
}

// Item 2: the liquid beside the boundary faces presses them, so a uniform
// shift of P_0 changes no grain velocity, shifts the total stress by
// exactly -P_0 and leaves the effective stress alone; at rest the total
// stress is -P_0 and the effective one zero (measured before: 1.151e5 Pa
// = -P_0 sum(L_b)/H at P_0 = -120 kPa, and stress_xy = 637 Pa).
TEST(Frame, TerzaghiTotalAndEffectiveStress)
{
  const Topology topology = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  const double H = topology.box.height, W = topology.box.width;
  ASSERT_EQ(static_cast<unsigned>(Side::right), 1u);
  ASSERT_EQ(static_cast<unsigned>(Side::bottom), 2u);
  for (const bool feeding : { true, false })
  {
    StepParameters steps;
    TensionParameters a = tension(feeding, 0), b = tension(feeding, -120e3);
    a.final_strain = b.final_strain = 2e-3;
    const TensionResult ra          = run_tension_test(
        topology, solid, MechanicsParameters(), a, steps, reference_state(topology));
    const TensionResult rb = run_tension_test(
        topology, solid, MechanicsParameters(), b, steps, reference_state(topology));
    ASSERT_EQ(ra.history.size(), rb.history.size());
    for (std::size_t k = 0; k < ra.history.size(); ++k)
    {
      const TensionRecord &x = ra.history[k], &y = rb.history[k];
      EXPECT_NEAR(y.stress_xx - x.stress_xx, 120e3, 1e-10 * 120e3) << "step " << k;
      EXPECT_NEAR(y.stress_yy - x.stress_yy, 120e3, 1e-10 * 120e3) << "step " << k;
      EXPECT_NEAR(y.effective_stress_xx, x.effective_stress_xx, 1e-10 * 120e3) << "step " << k;
      EXPECT_NEAR(y.effective_stress_yy, x.effective_stress_yy, 1e-10 * 120e3) << "step " << k;
      EXPECT_EQ(x.stress_xy, 0.);
      EXPECT_GT(x.effective_stress_xx, 0) << "pulled: the skeleton is in tension";
    }
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      EXPECT_EQ(ra.final_solution.grain_velocity[g], rb.final_solution.grain_velocity[g]);

    // At rest, in absolute pressures (no gauge): the total stress is -P_0.
    TensionParameters rest = tension(feeding, -120e3);
    rest.strain_rate       = 0;
    BoundaryConditions c   = tension_conditions(topology.box, rest);
    c.reference_pressure   = 0;
    NetworkSystem system(topology, solid, MechanicsParameters());
    const NetworkSolution s = system.solve(reference_state(topology), c);
    EXPECT_NEAR(through(s, Side::right) / s.side_length[1], 120e3, 1e-10 * 120e3);
    EXPECT_NEAR(-through(s, Side::bottom) / s.side_length[2], 120e3, 1e-10 * 120e3);
    EXPECT_NEAR(through(s, Side::left) / s.side_length[0], -120e3, 1e-10 * 120e3);
    // The lengths are the sides' up to the film of the free top (its liquid is not modelled).
    EXPECT_NEAR(s.side_length[1] / H, 1, 1e-2);
    EXPECT_NEAR(s.side_length[2] / W, 1, 1e-12);
    double v = 0;
    for (const Point &u : s.grain_velocity)
      v = std::max(v, u.norm());
    // (round-off of 1.2e5 Pa against viscous pressures: measured 1.4e-14 m/s)
    EXPECT_LT(v, 1e-8 * a.strain_rate * W) << "a uniform pressure moves no grain";
  }
}

// Item 3: the reported stress is the work-conjugate of the imposed pull:
// effective_stress_xx eps_dot A = dissipation at every step (A = W H, the box) (the measured
// reaction-based stress was; the volume average was 0.875 of it).
TEST(Frame, StressTimesRateIsTheDissipation)
{
  const Topology topology = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  for (const double P_0 : { 0., -20e3 })
    for (const bool feeding : { true, false })
    {
      MechanicsParameters mechanics;
      TensionParameters t   = tension(feeding, P_0);
      t.final_strain        = P_0 == 0 ? 0.04 : 0.01; // to 4 %: with bridges (4 form)
      const TensionResult r = run_tension_test(
          topology, solid, mechanics, t, StepParameters(), reference_state(topology));
      ASSERT_GT(r.history.size(), 5u);
      if (P_0 == 0)
        EXPECT_GT(r.history.back().n_bridges, 0u);
      for (const TensionRecord &x : r.history)
        EXPECT_NEAR(x.effective_stress_xx * topology.box.height * t.strain_rate * topology.box.width,
                    x.dissipation,
                    // P_0 = -20 kPa: the round-off of P_0 l (25 N/m) against the viscous 0.03 N/m
                    1e-10 * x.dissipation +
                        1e-14 * std::abs(P_0) * topology.box.height * t.strain_rate * topology.box.width)
            << "strain " << x.strain << ", P_0 " << P_0;
    }
}

// Item 10: with penalty constraints an imposed velocity that no film resists
// is held by the penalty (it was reported as "free in X: ... nothing is
// imposed on it"); an unimposed one is still reported as free.
TEST(Frame, PenaltyHoldsAnImposedButUnresistedGrain)
{
  Nuclei one;
  one.box = Box{ 100e-6, 100e-6 };
  one.positions.emplace_back(50e-6, 50e-6);
  one.orientations        = { 0.1 };
  const Topology topology = tessellate(one, BoundaryKind::box);
  const SolidState solid  = uniform_solid_state(topology, 0.9);
  MechanicsParameters mechanics;
  mechanics.constraints = ConstraintMethod::penalty;
  NetworkSystem system(topology, solid, mechanics);
  BoundaryConditions c;
  c[Side::left].fix_velocity   = true;
  c[Side::left].velocity       = 2e-6;
  c[Side::bottom].fix_velocity = true;
  NetworkSolution s;
  ASSERT_NO_THROW(s = system.solve(reference_state(topology), c));
  EXPECT_NEAR(s.grain_velocity[0].x(), 2e-6, 1e-12 * 2e-6);
  EXPECT_NEAR(s.grain_velocity[0].y(), 0, 1e-18);
  BoundaryConditions x_only;
  x_only[Side::left].fix_velocity = true;
  NetworkSystem other(topology, solid, mechanics);
  EXPECT_EQ(hottear::micro::testing::message_of<MechanicsError>(
                [&] { other.solve(reference_state(topology), x_only); }),
            "grain 0 is free in Y: no liquid film resists its motion and nothing is imposed on it");
}

// The boundary film as a half channel: its grain part is antisymmetric, a
// grain sliding along the side drags h_b V^t from vertex 0 to 1, the film
// keeps its width when the side moves with the grain, and its liquid pushes
// face and side apart with (L_b/2)(P_0 + P_1).
TEST(Frame, BoundaryFilmIsAHalfChannel)
{
  const double h = 2e-6, L = 50e-6, mu = 1.5e-3;
  const Point n(0, -1), t(1, 0); // the bottom side, vertex 0 on the left
  const BoundaryFilm film = boundary_film(h, L, mu, n, t);
  EXPECT_DOUBLE_EQ(film.conductance, h * h * h / (3 * mu * L));
  const Eigen::Matrix4d K = film_matrix(film);
  for (unsigned r = 0; r < 2; ++r)
    for (unsigned q = 2; q < 4; ++q)
      EXPECT_EQ(K(r, q), -K(q, r));
  EXPECT_TRUE(K.block(2, 2, 2, 2).isZero(0)) << "no velocity-velocity terms";
  // Sliding at V along the side: U_0 = h V drawn from vertex 0, delivered to 1.
  const double V = 3e-6;
  const Eigen::Vector4d slide(0, 0, V, 0);
  EXPECT_DOUBLE_EQ((K * slide)[0], h * V);
  EXPECT_DOUBLE_EQ((K * slide)[1], -h * V);
  // Moving towards the side with the side (V_w = V^n): no flux once the side's
  // own (L_b/2) V_w is added.
  const Eigen::Vector4d down(0, 0, 0, -V);
  EXPECT_NEAR((K * down)[0] + 0.5 * L * V, 0, 1e-30);
  EXPECT_NEAR((K * down)[1] + 0.5 * L * V, 0, 1e-30);
  // Pressures: the grain pushes the liquid towards the side with (L/2)(P_0 + P_1),
  // and the pressure-driven flow shears the face by h (P_0 - P_1) along t.
  const Eigen::Vector4d p(300, 100, 0, 0);
  const Eigen::Vector4d w = K * p;
  EXPECT_DOUBLE_EQ(w[3], 0.5 * L * 400 * n.y());
  EXPECT_DOUBLE_EQ(w[2], -h * 200);
  EXPECT_DOUBLE_EQ(w[0], film.conductance * 200);
  EXPECT_EQ(film_sweep(film, 0), h * t);
  EXPECT_EQ(film_sweep(film, 1), -h * t);
}

// Issue 12 (b): the force balance holds with pores, inside the RVE and
// touching the constrained sides: the forces through the left and right
// sides are equal and opposite, the bottom carries nothing (measured before:
// with 5 pores on the sides F_left + F_right = 0.497 F_right).
TEST(Frame, ExternalForcesSumToZeroWithPoresOnTheSides)
{
  const Topology topology = hottear::micro::testing::random_box_rve(200, 1);
  const SolidState solid  = uniform_solid_state(topology, 0.92);
  MechanicsParameters mechanics;
  for (const bool on_sides : { false, true })
    for (const bool strained : { false, true })
    {
      NetworkState state = strained ? strained_state(topology) : reference_state(topology);
      state.pore.assign(topology.n_channels(), 0);
      state.pore_pressure.assign(topology.n_channels(), 0);
      unsigned n_pores = 0, n_side = 0;
      for (unsigned c = 0; c < topology.n_channels() && n_pores < 10; ++c)
      {
        if (state.bridged[c])
          continue;
        const auto &v    = topology.channels[c].vertices;
        const bool side  = (topology.vertices[v[0]].sides | topology.vertices[v[1]].sides) &
                          (side_bit(Side::left) | side_bit(Side::right) | side_bit(Side::bottom));
        const bool inner = topology.vertices[v[0]].sides == 0 && topology.vertices[v[1]].sides == 0;
        if (!(on_sides ? side : inner) || c % 3 != 0)
          continue;
        state.pore[c]          = 1;
        state.pore_pressure[c] = -2e4 - 1e3 * n_pores;
        ++n_pores;
        n_side += side;
      }
      ASSERT_EQ(n_pores, 10u);
      NetworkSystem system(topology, solid, mechanics);
      const NetworkSolution s =
          system.solve(state, tension_conditions(topology.box, tension(false)));
      const double right = std::abs(through(s, Side::right));
      ASSERT_GT(right, 0);
      EXPECT_NEAR(through(s, Side::left) + through(s, Side::right), 0, 1e-10 * right)
          << (on_sides ? n_side : 0) << " pores on the sides, strained " << strained;
      EXPECT_NEAR(through(s, Side::bottom), 0, 1e-10 * right)
          << (on_sides ? n_side : 0) << " pores on the sides, strained " << strained;
    }
}
