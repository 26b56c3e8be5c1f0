#include <micro/base/exceptions.h>
#include <micro/solidification/wedge_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lattices.h"

using namespace hottear::micro;
using namespace hottear::micro::testing;

namespace
{
  /** Heights of one triangle per channel and per boundary face of a random box RVE. */
  std::vector<double>
  rve_heights(const unsigned n_grains, const std::uint64_t seed = 3)
  {
    RandomNucleiParameters p;
    p.n_grains          = n_grains;
    p.seed              = seed;
    const auto topology = tessellate(generate_random_nuclei(p), BoundaryKind::box);
    std::vector<double> heights;
    for (const auto &c : topology.channels)
      heights.push_back(c.height);
    for (const auto &f : topology.boundary_faces)
      heights.push_back(f.height);
    return heights;
  }

  /** g of one triangle of height @p height cooled in one advance() from the liquidus to @p
   * temperature. */
  double
  cooled_solid_fraction(const double height,
                        const double temperature,
                        const WedgeGrid &grid,
                        const AlloyParameters &alloy = {})
  {
    WedgeSolidification triangle(height, alloy, SolidificationModel::back_diffusion, grid);
    // -1 K/s: the step is as long as the temperature drop.
    triangle.advance(temperature, liquidus_temperature(alloy) - temperature);
    return triangle.solid_fraction();
  }

  /** Observed order of a sequence of errors on grids refined by 2. */
  double
  observed_order(const double coarse_error, const double fine_error)
  {
    return std::log2(std::abs(coarse_error) / std::abs(fine_error));
  }
} // namespace

TEST(SolidificationAlloy, ClosedFormsAndPhaseDiagram)
{
  const AlloyParameters a;
  EXPECT_DOUBLE_EQ(liquidus_temperature(a), 933.5 - 3.4);
  EXPECT_NEAR(eutectic_composition(a), (821 - 933.5) / -3.4, 1e-12);
  for (const double t : { 929., 920., 900., 860., 822. })
  {
    const double c_l = liquid_composition(a, t);
    const double g_s = scheil_solid_fraction(a, t);
    EXPECT_NEAR(c_l, 1. * std::pow(1 - g_s, 0.17 - 1), 1e-12 * c_l);
    const double g_l = lever_solid_fraction(a, t);
    if (g_l < 1)
    {
      EXPECT_NEAR(c_l, 1. / (1 - g_l * (1 - 0.17)), 1e-12 * c_l);
    }
    EXPECT_LE(g_l, 1.);
    EXPECT_GT(g_l, g_s);
  }
  EXPECT_EQ(scheil_solid_fraction(a, 931), 0.);
  EXPECT_EQ(scheil_solid_fraction(a, 821), 1.);
  // Lever: fully solid at the solidus T_m + m c_0 / k = 913.5 K.
  EXPECT_EQ(lever_solid_fraction(a, 913.4), 1.);
  EXPECT_LT(lever_solid_fraction(a, 913.6), 1.);
}

TEST(SolidificationAlloy, BadValuesThrowWithTheExactMessage)
{
  auto message = [](auto change)
  {
    AlloyParameters a;
    change(a);
    return message_of<InputError>([&] { check_alloy(a); });
  };
  EXPECT_EQ(message([](AlloyParameters &) {}), "");
  EXPECT_EQ(message([](AlloyParameters &a) { a.partition_coefficient = 1.2; }),
            "Partition coefficient = 1.2: it must lie in (0, 1) (a solute rejected by the solid).");
  EXPECT_EQ(message([](AlloyParameters &a) { a.liquidus_slope = 3.4; }),
            "Liquidus slope = 3.4 K/wt%: it must be negative (the solute lowers the liquidus).");
  EXPECT_EQ(message([](AlloyParameters &a) { a.nominal_composition = 0; }),
            "Nominal composition = 0 wt%: it must be > 0.");
  EXPECT_EQ(message([](AlloyParameters &a) { a.solid_diffusivity = -1e-13; }),
            "Solid diffusivity = -1e-13 m^2/s: it must be >= 0 (0 = no back-diffusion).");
  EXPECT_EQ(message([](AlloyParameters &a) { a.solid_diffusivity = NAN; }),
            "Solid diffusivity = nan m^2/s: it must be >= 0 (0 = no back-diffusion).");
  EXPECT_EQ(message([](AlloyParameters &a) { a.gibbs_thomson_coefficient = 0; }),
            "Gibbs-Thomson coefficient = 0 K m: it must be > 0.");
  EXPECT_EQ(message([](AlloyParameters &a) { a.shrinkage = 1; }),
            "Shrinkage = 1: it must lie in [0, 1).");
  EXPECT_EQ(message([](AlloyParameters &a) { a.eutectic_temperature = 940; }),
            "Eutectic temperature = 940 K: it must lie below the liquidus temperature Melting "
            "temperature + Liquidus slope * Nominal composition = 933.5 + (-3.4) * 1 = 930.1 K "
            "(a hypoeutectic alloy); lower it or the Nominal composition.");
  // The model checks its alloy.
  AlloyParameters bad;
  bad.entropy_of_fusion = -1;
  EXPECT_EQ(message_of<InputError>([&] { WedgeSolidification(50e-6, bad); }),
            "Entropy of fusion = -1 J/(m^3 K): it must be > 0.");
}

TEST(SolidificationAlloy, BadGridHeightTemperatureAndStepThrow)
{
  const AlloyParameters a;
  WedgeGrid grid;
  grid.n_cells = 1;
  EXPECT_EQ(message_of<InputError>([&] { WedgeSolidification(50e-6, a, {}, grid); }),
            "Cells = 1: the wedge grid needs between 2 and 10000 cells.");
  grid         = {};
  grid.grading = 0.5;
  EXPECT_EQ(message_of<InputError>([&] { WedgeSolidification(50e-6, a, {}, grid); }),
            "Grading = 0.5: it must lie in [1, 1e6] (1 = uniform cells).");
  EXPECT_EQ(message_of<InputError>(
                [&] {
                  WedgeSolidificationBatch({ 50e-6, 0. }, a);
                }),
            "Triangle height = 0 m (triangle 1): it must be > 0.");
  EXPECT_EQ(
      message_of<InputError>(
          [&] { WedgeSolidification(50e-6, a, SolidificationModel::back_diffusion, {}, 900); }),
      "Initial temperature = 900 K: the triangles start fully liquid, at or above the liquidus "
      "930.1 K.");
  WedgeSolidification triangle(50e-6, a);
  EXPECT_EQ(message_of<InputError>([&] { triangle.advance(920, 0); }),
            "Time step = 0 s: it must be > 0.");
}

TEST(SolidificationScheil, ClosedFormSwitchIsExactAndReachesTheEutectic)
{
  const AlloyParameters a;
  WedgeSolidificationBatch batch({ 20e-6, 60e-6 }, a, SolidificationModel::scheil);
  double temperature = liquidus_temperature(a);
  while (!batch.eutectic_reached())
  {
    temperature -= 0.7;
    batch.advance(temperature, 0.7);
    for (unsigned t = 0; t < 2; ++t)
    {
      if (batch.eutectic_reached())
        continue;
      const double g = batch.solid_fraction(t);
      EXPECT_NEAR(batch.liquid_composition(), std::pow(1 - g, 0.17 - 1), 1e-12 * 33);
      EXPECT_NEAR(batch.total_solute(t), 1., 1e-13);
    }
  }
  // T_E lies inside the last step: the rest of the liquid, 1 - g_Scheil(T_E) (about 1.5 %),
  // turns eutectic there.
  const double g_e = 1 - std::pow(eutectic_composition(a), 1 / (0.17 - 1));
  EXPECT_NEAR(g_e, 0.985, 1e-3);
  for (unsigned t = 0; t < 2; ++t)
  {
    EXPECT_EQ(batch.solid_fraction(t), 1.);
    EXPECT_NEAR(batch.eutectic_fraction(t), 1 - g_e, 1e-14);
    EXPECT_NEAR(batch.total_solute(t), 1., 1e-13);
  }
  EXPECT_LE(temperature, 821.);
  EXPECT_GT(temperature, 821. - 0.7);
}

TEST(SolidificationBackDiffusion, ZeroDiffusivityReproducesScheilToTheTimeStepError)
{
  // Without diffusion the front flux carries exactly the interface composition
  // into the solid whatever the profile inside, so only the time discretization
  // separates g from Scheil: BDF2, second order in the sub-step control.
  AlloyParameters a;
  a.solid_diffusivity = 0;
  const double t_end  = 846; // Scheil g = 0.980
  const double exact  = scheil_solid_fraction(a, t_end);
  std::vector<double> errors;
  for (const double theta : { 0.1, 0.05, 0.025 })
  {
    WedgeGrid grid;
    grid.max_liquid_change = theta;
    errors.push_back(cooled_solid_fraction(40e-6, t_end, grid, a) - exact);
  }
  // Documented: |error of g| <= 3.1e-5 (0.15 % of 1 - g) with the default control.
  EXPECT_LT(std::abs(errors[1]), 3.5e-5);
  EXPECT_GT(observed_order(errors[0], errors[1]), 1.7);
  EXPECT_GT(observed_order(errors[1], errors[2]), 1.7);
  // The grid does not matter (to rounding).
  WedgeGrid coarse;
  coarse.n_cells = 3;
  EXPECT_NEAR(cooled_solid_fraction(40e-6, t_end, coarse, a) - exact, errors[1], 1e-12);

  // Every triangle, whatever its height, follows Scheil along the path.
  WedgeSolidificationBatch batch(rve_heights(20), a);
  double temperature = liquidus_temperature(a);
  while (temperature > 850)
  {
    temperature -= 1;
    batch.advance(temperature, 1);
    const double g = scheil_solid_fraction(a, temperature);
    // Documented: within 0.08 % of the liquid fraction with 1 s caller steps.
    for (unsigned t = 0; t < batch.n_triangles(); ++t)
      ASSERT_NEAR(batch.solid_fraction(t), g, 1e-3 * (1 - g)) << t << " at " << temperature;
  }
}

TEST(SolidificationBackDiffusion, LargeDiffusivityApproachesTheLeverRule)
{
  const double t_end = 918; // lever g = 0.91, Scheil g = 0.82
  AlloyParameters a;
  double previous = 1;
  for (const double d : { 1e-11, 1e-10, 1e-9, 1e-8, 1e-7 })
  {
    a.solid_diffusivity = d;
    const double g      = cooled_solid_fraction(50e-6, t_end, {}, a);
    const double gap    = lever_solid_fraction(a, t_end) - g;
    EXPECT_GT(gap, 0.) << d;
    EXPECT_LT(gap, previous) << d;
    previous = gap;
  }
  // The gap falls like 1 / D_s: 3.7e-4 at 1e-8 m^2/s, 3.7e-5 at 1e-7 m^2/s.
  EXPECT_LT(previous, 5e-5);
  // Past the lever solidus the triangle is fully solid (without eutectic), its solid uniform at
  // c_0.
  WedgeSolidification triangle(50e-6, a);
  triangle.advance(905, liquidus_temperature(a) - 905);
  EXPECT_TRUE(triangle.fully_solid());
  EXPECT_EQ(triangle.solid_fraction(), 1.);
  EXPECT_NEAR(triangle.mean_solid_composition(), 1., 1e-12);
  for (const double c : triangle.solid_profile())
    EXPECT_NEAR(c, 1., 5e-4);
}

TEST(SolidificationBackDiffusion, SoluteIsConservedInEveryTriangle)
{
  const AlloyParameters a;
  for (const auto scheme : { DiffusionScheme::bdf2, DiffusionScheme::backward_euler })
  {
    WedgeGrid grid;
    grid.time_scheme = scheme;
    WedgeSolidificationBatch batch(rve_heights(30), a, SolidificationModel::back_diffusion, grid);
    // Cool, reheat into the mushy zone and above the liquidus, cool to the eutectic.
    std::vector<double> path;
    for (double t = 929; t > 895; t -= 1.5)
      path.push_back(t);
    for (double t = 896; t < 932; t += 2)
      path.push_back(t);
    for (double t = 929; t > 815; t -= 2.5)
      path.push_back(t);
    double worst = 0;
    for (const double t : path)
    {
      batch.advance(t, 1);
      for (unsigned k = 0; k < batch.n_triangles(); ++k)
        worst = std::max(worst, std::abs(batch.total_solute(k) - 1));
    }
    EXPECT_TRUE(batch.eutectic_reached());
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(SolidificationBackDiffusion, SolidFractionGrowsAndFilmsNarrowMonotonically)
{
  const AlloyParameters a;
  WedgeSolidificationBatch batch(rve_heights(30), a);
  std::vector<double> g(batch.n_triangles(), 0.), h(batch.n_triangles());
  for (unsigned t = 0; t < batch.n_triangles(); ++t)
    h[t] = batch.half_width(t);
  double temperature = liquidus_temperature(a);
  for (const double step : { 0.01, 0.3, 1., 3., 0.5, 2. })
    for (int i = 0; i < 12; ++i)
    {
      temperature -= step;
      batch.advance(temperature, step);
      for (unsigned t = 0; t < batch.n_triangles(); ++t)
      {
        ASSERT_GE(batch.solid_fraction(t), g[t]) << t;
        ASSERT_LE(batch.half_width(t), h[t]) << t;
        ASSERT_GE(batch.front_speed(t), 0.) << t;
        ASSERT_NEAR(batch.front_speed(t) * step,
                    batch.front_position(t) - batch.height(t) * std::sqrt(g[t]),
                    1e-12 * batch.height(t));
        g[t] = batch.solid_fraction(t);
        h[t] = batch.half_width(t);
      }
    }
  EXPECT_LT(temperature, 880.);
}

TEST(SolidificationBackDiffusion, SmallTrianglesSolidifyFurtherAtTheSameTemperature)
{
  // The triangle's Fourier number D_s t / H^2: narrow channels close first.
  const AlloyParameters a;
  WedgeSolidificationBatch batch({ 5e-6, 15e-6, 30e-6, 60e-6, 120e-6 }, a);
  for (const double t_end : { 925., 905., 880. })
  {
    batch.advance(t_end, batch.temperature() - t_end);
    for (unsigned t = 0; t < batch.n_triangles(); ++t)
    {
      // Up to the time-step error (below Scheil by 0.014 % of 1 - g for 120 um at 925 K).
      const double scheil = scheil_solid_fraction(a, t_end);
      EXPECT_GE(batch.solid_fraction(t), scheil - 1e-3 * (1 - scheil));
      EXPECT_LE(batch.solid_fraction(t), lever_solid_fraction(a, t_end));
      if (t > 0 && batch.solid_fraction(t) < 1)
      {
        EXPECT_LT(batch.solid_fraction(t), batch.solid_fraction(t - 1)) << t_end << " " << t;
      }
    }
  }
  // At 880 K the 5 and 15 um triangles are solid, the 120 um one still has 3.3 %
  // liquid (Scheil: 3.6 %).
  EXPECT_TRUE(batch.fully_solid(0));
  EXPECT_TRUE(batch.fully_solid(1));
  EXPECT_NEAR(1 - batch.solid_fraction(4), 0.033, 0.001);
}

TEST(SolidificationBackDiffusion, IdenticalTrianglesGiveIdenticalSolutions)
{
  WedgeSolidificationBatch batch({ 37e-6, 21e-6, 37e-6 }, AlloyParameters{});
  for (double t = 928; t > 860; t -= 1.7)
  {
    batch.advance(t, 1.7);
    ASSERT_EQ(batch.solid_fraction(0), batch.solid_fraction(2));
    ASSERT_EQ(batch.front_speed(0), batch.front_speed(2));
  }
}

TEST(SolidificationBackDiffusion, SpaceConvergenceAtAFixedTemperature)
{
  // g at 892.6 K after cooling at -1 K/s (about 0.96 for H = 40 um), on
  // n = 10, 20, 40 cells against 320 cells, the same fine sub-step control.
  WedgeGrid grid;
  grid.max_liquid_change = 0.01;
  grid.n_cells           = 320;
  const double reference = cooled_solid_fraction(40e-6, 892.6, grid);
  std::vector<double> errors;
  for (const unsigned n : { 10u, 20u, 40u })
  {
    grid.n_cells = n;
    errors.push_back(cooled_solid_fraction(40e-6, 892.6, grid) - reference);
  }
  // Documented: -2.0e-4, -5.3e-5, -1.3e-5 (second order; 0.14 % of 1 - g with the default 20).
  EXPECT_LT(std::abs(errors[1]), 7e-5);
  EXPECT_GT(observed_order(errors[0], errors[1]), 1.7);
  EXPECT_GT(observed_order(errors[1], errors[2]), 1.7);
}

TEST(SolidificationBackDiffusion, TimeConvergenceAtAFixedTemperature)
{
  // The same g against max liquid change 0.001, n = 20.
  WedgeGrid grid;
  for (const auto scheme : { DiffusionScheme::bdf2, DiffusionScheme::backward_euler })
  {
    grid.time_scheme       = scheme;
    grid.max_liquid_change = 0.001;
    const double reference = cooled_solid_fraction(40e-6, 892.6, grid);
    std::vector<double> errors;
    for (const double theta : { 0.1, 0.05, 0.025 })
    {
      grid.max_liquid_change = theta;
      errors.push_back(cooled_solid_fraction(40e-6, 892.6, grid) - reference);
    }
    if (scheme == DiffusionScheme::bdf2)
    {
      // Documented: -1.3e-4, -3.5e-5, -9.3e-6 (0.09 % of 1 - g with the default 0.05).
      EXPECT_LT(std::abs(errors[1]), 4e-5);
      EXPECT_GT(observed_order(errors[0], errors[1]), 1.5);
      EXPECT_GT(observed_order(errors[1], errors[2]), 1.7);
    }
    else
    {
      EXPECT_GT(observed_order(errors[0], errors[1]), 0.8);
      EXPECT_LT(observed_order(errors[0], errors[1]), 1.3);
      EXPECT_GT(observed_order(errors[1], errors[2]), 0.8);
    }
  }
}

TEST(SolidificationBackDiffusion, EutecticTakesTheRemainingLiquidAtTE)
{
  const AlloyParameters a;
  // 100 um keeps liquid down to T_E; 10 um is solid long before.
  WedgeSolidificationBatch batch({ 100e-6, 10e-6 }, a);
  batch.advance(821.5, liquidus_temperature(a) - 821.5);
  EXPECT_FALSE(batch.eutectic_reached());
  const double g_before = batch.solid_fraction(0);
  EXPECT_GT(g_before, scheil_solid_fraction(a, 821.5));
  EXPECT_NEAR(g_before, 0.99513, 2e-4); // 1,000-cell fixed-grid solution: 0.99513
  EXPECT_TRUE(batch.fully_solid(1));
  batch.advance(820, 1.5); // crosses T_E at a third of the step
  EXPECT_TRUE(batch.eutectic_reached());
  EXPECT_EQ(batch.solid_fraction(0), 1.);
  EXPECT_NEAR(batch.eutectic_fraction(0), 1 - g_before, 2e-4);
  EXPECT_EQ(batch.eutectic_fraction(1), 0.);
  EXPECT_NEAR(batch.liquid_composition(), eutectic_composition(a), 1e-12);
  for (unsigned t = 0; t < 2; ++t)
    EXPECT_NEAR(batch.total_solute(t), 1., 1e-10);
  // The film closed within that step.
  EXPECT_NEAR(batch.front_speed(0) * 1.5, 100e-6 * (1 - std::sqrt(g_before)), 1e-9 * 100e-6);
  // Nothing changes below T_E.
  batch.advance(800, 5);
  EXPECT_EQ(batch.solid_fraction(0), 1.);
  EXPECT_EQ(batch.front_speed(0), 0.);
}

TEST(SolidificationBackDiffusion, RemeltingAboveTheLiquidusLeavesLiquid)
{
  const AlloyParameters a;
  WedgeSolidification triangle(30e-6, a);
  triangle.advance(915, 15);
  EXPECT_GT(triangle.solid_fraction(), 0.85);
  triangle.advance(925, 10);
  EXPECT_LT(triangle.solid_fraction(), lever_solid_fraction(a, 925) + 1e-9);
  EXPECT_GT(triangle.solid_fraction(), 0.);
  triangle.advance(935, 10);
  EXPECT_EQ(triangle.solid_fraction(), 0.);
  EXPECT_EQ(triangle.liquid_composition(), 1.);
  EXPECT_NEAR(triangle.total_solute(), 1., 1e-14);
  // And it solidifies again as a fresh triangle.
  WedgeSolidification fresh(30e-6, a);
  fresh.advance(915, 15.1);
  triangle.advance(915, 20);
  EXPECT_NEAR(triangle.solid_fraction(), fresh.solid_fraction(), 2e-3);
}

TEST(SolidificationLever, ClosedFormSwitch)
{
  const AlloyParameters a;
  WedgeSolidification triangle(50e-6, a, SolidificationModel::lever);
  for (const double t : { 925., 918., 914. })
  {
    triangle.advance(t, 1);
    EXPECT_DOUBLE_EQ(triangle.solid_fraction(), lever_solid_fraction(a, t));
    EXPECT_NEAR(triangle.mean_solid_composition(), 0.17 * liquid_composition(a, t), 1e-12);
    EXPECT_NEAR(triangle.total_solute(), 1., 1e-13);
  }
  triangle.advance(913, 1);
  EXPECT_TRUE(triangle.fully_solid());
  EXPECT_NEAR(triangle.total_solute(), 1., 1e-13);
}
