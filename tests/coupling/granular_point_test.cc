// The granular RVE of a coupled point (Coupling/RVE = granular,
// coupling/casting/granular_point.h): the liquid answer before the window,
// the RVE built at the first call in the window (frozen at the point's g_s,
// or solidified from the liquidus to the point's temperature), the sign of
// its stress and its supply tr(D) A, held statuses, restore and save/load
// bitwise.

#include <gtest/gtest.h>

#include <micro/microstructure/nuclei.h>

#include <coupling/casting/granular_point.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

using namespace hottear;
using namespace hottear::coupling;

namespace
{
  /** The casting's Scheil path of examples/casting (liquidus 918 K, T_m 933 K, k 0.13, solidus 850 K). */
  double
  scheil(const double T)
  {
    if (T >= 918.)
      return 0.;
    if (T <= 850.)
      return 1.;
    return 1. - std::pow((933. - T) / 15., 1. / (0.13 - 1.));
  }

  DummyRve::Settings
  liquid_settings()
  {
    DummyRve::Settings s;
    s.solid_fraction = scheil;
    return s;
  }

  micro::GranularRveParameters
  frozen_rve()
  {
    micro::GranularRveParameters p;
    p.nuclei.n_grains = 30;
    p.nuclei.seed     = 3;
    p.solidify        = false;
    return p;
  }

  micro::MacroInput
  input(const double dxx, const double dyy, const double p, const double T0, const double T1)
  {
    micro::MacroInput in;
    in.strain_rate       = { { dxx, dyy, 0. } };
    in.liquid_pressure   = p;
    in.temperature_start = T0;
    in.temperature_end   = T1;
    return in;
  }

  bool
  same(const micro::MacroOutput &a, const micro::MacroOutput &b)
  {
    return a.status == b.status && a.stress == b.stress && a.effective_stress == b.effective_stress &&
           a.tangent == b.tangent && a.permeability == b.permeability &&
           std::memcmp(&a.liquid_supply, &b.liquid_supply, sizeof(double)) == 0 &&
           a.pore_fraction == b.pore_fraction && a.solid_fraction == b.solid_fraction &&
           a.n_steps == b.n_steps;
  }

  double
  area(const micro::GranularRveParameters &p)
  {
    const double edge = micro::box_edge_for(p.nuclei.n_grains, p.nuclei.mean_grain_diameter);
    return edge * edge;
  }
} // namespace

// Above the window: no RVE, a liquid answer (sigma' = 0, sigma = -P I, supply tr(D) A).
TEST(GranularPoint, LiquidBeforeTheWindow)
{
  GranularPoint point(frozen_rve(), liquid_settings(), 0.85, 0., 930.);
  const micro::MacroOutput out = point.advance(input(2e-3, -1e-3, 1e5, 930., 900.), 1.);
  EXPECT_EQ(out.status, micro::MicroStatus::ok);
  EXPECT_EQ(out.n_steps, 0u);
  EXPECT_EQ(out.effective_stress[0], 0.);
  EXPECT_EQ(out.stress[0], -1e5);
  EXPECT_EQ(out.stress[1], -1e5);
  EXPECT_NEAR(out.liquid_supply, 1e-3 * area(frozen_rve()), 1e-12 * area(frozen_rve()));
  EXPECT_DOUBLE_EQ(out.solid_fraction, scheil(900.));
}

// In the window: a frozen scene takes the point's g_s; the effective stress
// has the sign of the dominant strain rate (and both signs in pure shear);
// the supply is tr(D) A of the RVE's periodic cell.
TEST(GranularPoint, FrozenRveAtThePointsSolidFraction)
{
  const auto rve = frozen_rve();
  GranularPoint point(rve, liquid_settings(), 0.85, 0., 860.);
  const double T0 = 853., T1 = 852.9;
  const micro::MacroOutput out = point.advance(input(2e-3, -1e-3, 1e5, T0, T1), 1.);
  ASSERT_EQ(out.status, micro::MicroStatus::ok) << out.reason;
  EXPECT_GT(out.n_steps, 0u);
  EXPECT_NEAR(out.solid_fraction, scheil(T0), 1e-9);
  EXPECT_GT(out.effective_stress[0], 0.);
  EXPECT_NEAR(out.stress[0], out.effective_stress[0] - 1e5, 1e-9 * 1e5);
  // The supply at the step's end geometry: tr(D) A exp(tr(D) dt).
  EXPECT_NEAR(out.liquid_supply, 1e-3 * area(rve) * std::exp(1e-3), 1e-6 * 1e-3 * area(rve));
  // Pure shear: tension along x, compression along y, and both turn with D.
  GranularPoint shear(rve, liquid_settings(), 0.85, 0., 860.);
  const micro::MacroOutput s = shear.advance(input(1e-3, -1e-3, 1e5, T0, T1), 1.);
  ASSERT_EQ(s.status, micro::MicroStatus::ok) << s.reason;
  EXPECT_GT(s.effective_stress[0], 0.);
  EXPECT_LT(s.effective_stress[1], 0.);
  EXPECT_NEAR(s.liquid_supply, 0., 1e-12 * area(rve) * 1e-3);
  GranularPoint other(rve, liquid_settings(), 0.85, 0., 860.);
  const micro::MacroOutput c = other.advance(input(-1e-3, 1e-3, 1e5, T0, T1), 1.);
  ASSERT_EQ(c.status, micro::MicroStatus::ok) << c.reason;
  EXPECT_LT(c.effective_stress[0], 0.);
  EXPECT_GT(c.effective_stress[1], 0.);
}

// restore() undoes an advance (also the one that built the RVE), and a
// saved point continues bitwise after load() into a fresh one.
TEST(GranularPoint, RestoreAndSaveLoadBitwise)
{
  const auto rve = frozen_rve();
  GranularPoint point(rve, liquid_settings(), 0.85, 0., 870.);
  point.advance(input(1e-3, -1e-3, 1e5, 870., 855.), 1.); // liquid
  const micro::MacroOutput built = point.advance(input(1e-3, -1e-3, 1e5, 853., 852.9), 1.);
  point.restore();
  EXPECT_TRUE(same(point.advance(input(1e-3, -1e-3, 1e5, 853., 852.9), 1.), built));
  std::ostringstream saved;
  point.save(saved);
  const micro::MacroOutput next = point.advance(input(1.5e-3, -0.5e-3, 1e5, 852.9, 852.8), 1.);
  point.restore();
  EXPECT_TRUE(same(point.advance(input(1.5e-3, -0.5e-3, 1e5, 852.9, 852.8), 1.), next));

  GranularPoint copy(rve, liquid_settings(), 0.85, 0., 870.);
  std::istringstream in(saved.str());
  copy.load(in);
  EXPECT_TRUE(same(copy.advance(input(1.5e-3, -0.5e-3, 1e5, 852.9, 852.8), 1.), next));
  std::istringstream bad("junk");
  EXPECT_THROW(copy.load(bad), std::runtime_error);
}

// A solidifying scene of the casting's alloy: built from the liquidus to
// the point's temperature, its g_s at the first call is the casting's
// there, and it keeps solidifying during the load (g_s rises with cooling).
TEST(GranularPoint, SolidifiesFromTheLiquidusToThePointsTemperature)
{
  micro::GranularRveParameters rve = frozen_rve();
  rve.solidify                                = true;
  rve.solidification.model                    = micro::SolidificationModel::scheil;
  rve.solidification.alloy.partition_coefficient = 0.13;
  rve.solidification.alloy.liquidus_slope     = -3.4;
  rve.solidification.alloy.nominal_composition = 15. / 3.4;
  rve.solidification.alloy.melting_temperature = 933.;
  rve.solidification.alloy.eutectic_temperature = 850.;
  rve.temperature_step                        = 1.;
  rve.solidify_during_load                    = true;
  GranularPoint point(rve, liquid_settings(), 0.85, 0., 925.);
  // Cooling at 1 K/s through the liquidus (918 K at t = 7 s) to 853 K (g_s = 0.854) at t = 72 s.
  double T = 925.;
  while (scheil(T) < 0.85)
  {
    const micro::MacroOutput out = point.advance(input(1e-3, -1e-3, 1e5, T, T - 2.), 2.);
    EXPECT_EQ(out.n_steps, 0u);
    T -= 2.;
  }
  const micro::MacroOutput first = point.advance(input(1e-3, -1e-3, 1e5, T, T - 0.5), 0.5);
  ASSERT_EQ(first.status, micro::MicroStatus::ok) << first.reason;
  EXPECT_GT(first.n_steps, 0u);
  EXPECT_NEAR(first.solid_fraction, scheil(T - 0.5), 0.01);
  const micro::MacroOutput second = point.advance(input(1e-3, -1e-3, 1e5, T - 0.5, T - 1.), 0.5);
  ASSERT_NE(second.status, micro::MicroStatus::failed) << second.reason;
  EXPECT_GT(second.solid_fraction, first.solid_fraction);
}
