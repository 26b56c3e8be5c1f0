// The channel element against the closed forms of spec section 3.

#include <micro/channel/channel_element.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hottear::micro;

namespace
{
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  struct Element
  {
    double              h = 2e-6, L = 40e-6, delta_t = 3e-6;
    ChannelMaterial     material;
    ChannelOverlap      overlap = channel_overlap(L, delta_t);
    ChannelCoefficients c       = channel_coefficients(h, overlap, material);
    Eigen::Matrix<double, 6, 6> E = channel_matrix(h, overlap, c);
  };

  Vector6
  state(const double P_i, const double P_j, const double Va_n, const double Vb_n,
        const double Va_t, const double Vb_t)
  {
    Vector6 U;
    U << P_i, P_j, Va_n, Vb_n, Va_t, Vb_t;
    return U;
  }
} // namespace

TEST(ChannelElement, OverlapGeometry)
{
  const auto o = channel_overlap(40e-6, 3e-6);
  EXPECT_DOUBLE_EQ(o.L_c, 37e-6);
  EXPECT_DOUBLE_EQ(o.L_ja, 18.5e-6);
  EXPECT_DOUBLE_EQ(o.L_ia, 21.5e-6);
  EXPECT_DOUBLE_EQ(o.L_jb, 21.5e-6);
  EXPECT_DOUBLE_EQ(o.L_ib, 18.5e-6);
  EXPECT_EQ(channel_overlap(40e-6, -50e-6).L_c, 0.);
}

TEST(ChannelElement, PlanePoiseuilleBetweenFixedGrains)
{
  // U_i = C1 (P_i - P_j) with C1 = 2h^3 / (3 mu L_c): the flux of plane
  // Poiseuille flow through a gap 2h long L_c, per unit depth.
  const Element e;
  const Vector6 W = e.E * state(1000., 0., 0, 0, 0, 0);
  const double  expected = 2 * std::pow(e.h, 3) / (3 * e.material.viscosity * e.overlap.L_c) * 1000.;
  EXPECT_NEAR(W(0), expected, 1e-14 * expected);
  EXPECT_NEAR(W(1), -expected, 1e-14 * expected);
}

TEST(ChannelElement, SqueezeFlowForceAndFluxes)
{
  // Grain b moves away at V: the pressure p = (3 mu V / 4 h^3)(X^2 - (L_c/2)^2)
  // integrates to the force mu (L_c / 2h)^3 V on b; the vertices feed
  // U_i = L_ib V_b - L_ia V_a and U_j = L_jb V_b - L_ja V_a.
  const Element e;
  const double  V = 1e-5;
  const Vector6 W = e.E * state(0, 0, 0, V, 0, 0);
  // Midpoint rule on the parabolic profile (exact to 1e-8 with 4000 cells).
  const double mu = e.material.viscosity, Lc = e.overlap.L_c;
  double       integral = 0;
  const int    n        = 4000;
  for (int k = 0; k < n; ++k)
    {
      const double X = -Lc / 2 + (k + 0.5) * Lc / n;
      integral += 3 * mu * V / (4 * std::pow(e.h, 3)) * (X * X - Lc * Lc / 4) * Lc / n;
    }
  EXPECT_NEAR(W(3), -integral, 1e-7 * std::abs(integral)); // force of b on the liquid
  EXPECT_NEAR(W(3), mu * std::pow(Lc / (2 * e.h), 3) * V, 1e-14 * std::abs(W(3)));
  EXPECT_NEAR(W(0), e.overlap.L_ib * V, 1e-20);
  EXPECT_NEAR(W(1), e.overlap.L_jb * V, 1e-20);
  // Mass: the vertices supply what the opening channel takes in.
  EXPECT_NEAR(W(0) + W(1), e.L * V, 1e-20);
}

TEST(ChannelElement, PureShear)
{
  // Tangential force mu (L_c / 2h)(V_b - V_a); the film drags the flux
  // 2h (V_a + V_b) / 2 from vertex i to vertex j.
  const Element e;
  const double  Va = -2e-5, Vb = 3e-5;
  const Vector6 W = e.E * state(0, 0, 0, 0, Va, Vb);
  const double  force = e.material.viscosity * e.overlap.L_c / (2 * e.h) * (Vb - Va);
  EXPECT_NEAR(W(5), force, 1e-14 * std::abs(force));
  EXPECT_NEAR(W(4), -force, 1e-14 * std::abs(force));
  EXPECT_NEAR(W(0), 2 * e.h * (Va + Vb) / 2, 1e-22);
  EXPECT_NEAR(W(1), -2 * e.h * (Va + Vb) / 2, 1e-22);
}

TEST(ChannelElement, AntisymmetricCouplingAndNonNegativeDissipation)
{
  const Element               e;
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  S.block<2, 2>(0, 0) << e.c.C1, -e.c.C1, -e.c.C1, e.c.C1;
  S.block<2, 2>(2, 2) << e.c.C2, -e.c.C2, -e.c.C2, e.c.C2;
  S.block<2, 2>(4, 4) << e.c.C3, -e.c.C3, -e.c.C3, e.c.C3;
  const Eigen::Matrix<double, 6, 6> A = e.E - S;
  EXPECT_EQ((A + A.transpose()).norm(), 0.); // exactly antisymmetric
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial)
    {
      const Vector6 U = state(1e3 * u(rng), 1e3 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng),
                              1e-5 * u(rng), 1e-5 * u(rng));
      const double  dissipation = U.dot(e.E * U);
      const double  expected    = e.c.C1 * std::pow(U(0) - U(1), 2) +
                              e.c.C2 * std::pow(U(3) - U(2), 2) +
                              e.c.C3 * std::pow(U(5) - U(4), 2);
      ASSERT_NEAR(dissipation, expected, 1e-9 * expected);
      ASSERT_GE(expected, 0.);
    }
}

TEST(ChannelElement, NoOverlapMeansNoNormalOrShearResistance)
{
  ChannelMaterial material;
  material.pipe_radius = 1e-6;
  const auto o         = channel_overlap(40e-6, 45e-6); // faces slid past each other
  const auto c         = channel_coefficients(2e-6, o, material);
  EXPECT_EQ(c.C2, 0.);
  EXPECT_EQ(c.C3, 0.);
  // The ends still connect, through film and pipe of the minimum overlap.
  const double L_min = material.minimum_overlap * 40e-6;
  EXPECT_DOUBLE_EQ(c.C1, 2 * std::pow(2e-6, 3) / (3 * 1.5e-3 * L_min) +
                           M_PI * std::pow(1e-6, 4) / (8 * 1.5e-3 * 100e-6 * L_min));
}
