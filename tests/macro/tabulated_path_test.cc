// The tabulated solidification path (the form in which the micro path reaches
// macro): interpolation, the enthalpy relation built on it, the eutectic
// release, bad tables, and a Scheil table against the built-in scheil path on
// a slab.
#include <macro/base/exceptions.h>
#include <macro/material/enthalpy_relation.h>
#include <macro/material/tabulated_path.h>
#include <macro/thermal/thermal_model.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;

  void
  expect_table_error(const std::vector<PathPoint> &points, const std::string &expected)
  {
    try
    {
      TabulatedPath path(points, "test.csv");
      FAIL() << "no error; expected: " << expected;
    }
    catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }

  TEST(TabulatedPath, InterpolatesLinearlyInEitherOrder)
  {
    const std::vector<PathPoint> cooling = {
      { 920., 0. }, { 900., 0.5 }, { 850., 0.9 }, { 840., 1. }
    };
    for (const bool reversed : { false, true })
    {
      std::vector<PathPoint> points = cooling;
      if (reversed)
        std::reverse(points.begin(), points.end());
      const TabulatedPath path(points, "test");
      EXPECT_DOUBLE_EQ(path.liquidus(), 920.);
      EXPECT_DOUBLE_EQ(path.solidus(), 840.);
      EXPECT_DOUBLE_EQ(path.solid_fraction(930.), 0.);
      EXPECT_DOUBLE_EQ(path.solid_fraction(910.), 0.25);
      EXPECT_DOUBLE_EQ(path.solid_fraction(900.), 0.5);
      EXPECT_DOUBLE_EQ(path.solid_fraction(875.), 0.7);
      EXPECT_DOUBLE_EQ(path.solid_fraction(830.), 1.);
      // One-sided from below at a row.
      EXPECT_DOUBLE_EQ(path.solid_fraction_derivative(900.), -0.4 / 50.);
      EXPECT_DOUBLE_EQ(path.solid_fraction_derivative(845.), -0.1 / 10.);
      EXPECT_EQ(path.points(), cooling);
    }
  }

  TEST(TabulatedPath, EnthalpyIsExactAndInvertible)
  {
    const TabulatedPath path({ { 920., 0. }, { 900., 0.5 }, { 850., 0.9 }, { 840., 1. } }, "test");
    const double c = 2.7e6, latent = 1.08e9;
    const EnthalpyRelation relation(c, latent, &path);
    // The latent heat released between two temperatures is Λ Δg_s of the table.
    EXPECT_NEAR(relation.enthalpy(900.) - relation.enthalpy(850.), c * 50. + latent * 0.4, 1e-6);
    for (double t = 830.; t <= 930.; t += 0.37)
      EXPECT_NEAR(relation.temperature(relation.enthalpy(t)), t, 1e-9) << t;
  }

  TEST(TabulatedPath, NonMonotoneTableIsRefused)
  {
    expect_table_error({ { 920., 0. }, { 900., 0.5 }, { 880., 0.4 }, { 840., 1. } },
                       "solidification path table of test.csv: row 2 (T = 880 K, g_s = 0.4) after "
                       "row 1 (T = 900 K, g_s = 0.5): the table is not monotone");
  }

  TEST(TabulatedPath, TemperaturesMustBeStrictlyOrdered)
  {
    expect_table_error({ { 920., 0. }, { 900., 0.5 }, { 900., 0.6 }, { 840., 1. } },
                       "row 2 (T = 900 K, g_s = 0.6) after row 1 (T = 900 K, g_s = 0.5): "
                       "temperatures must be strictly decreasing");
  }

  TEST(TabulatedPath, EndsMustBeLiquidAndSolid)
  {
    expect_table_error({ { 920., 0.1 }, { 840., 1. } },
                       "row 0 (T = 920 K, g_s = 0.1) is the hottest row: it must be liquid");
    expect_table_error({ { 920., 0. }, { 840., 0.9 } },
                       "is the coldest row: it must be solid (g_s = 1)");
    expect_table_error({ { 920., 0. } }, "it has 1 rows; a path needs at least 2");
    expect_table_error({ { 920., 0. }, { 840., 1.5 } }, "the solid fraction must lie in [0, 1]");
    expect_table_error({ { NAN, 0. }, { 840., 1. } }, "temperatures must be finite and positive");
  }

  TEST(TabulatedPath, EutecticJumpIsReleasedOverTheInterval)
  {
    // Primary solidification down to 821.2 K (g_s = 0.9), eutectic at 821 K.
    const std::vector<PathPoint> primary = {
      { 930., 0. }, { 900., 0.5 }, { 822., 0.8 }, { 821.2, 0.9 }
    };
    const TabulatedPath path = TabulatedPath::with_eutectic_release(primary, 821., 0.5, "test");
    const std::vector<PathPoint> expected = {
      { 930., 0. }, { 900., 0.5 }, { 822., 0.8 }, { 821.5, 0.8 + 0.5 / 0.8 * 0.1 }, { 821., 1. }
    };
    ASSERT_EQ(path.points().size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
    {
      EXPECT_DOUBLE_EQ(path.points()[k].first, expected[k].first) << k;
      EXPECT_NEAR(path.points()[k].second, expected[k].second, 1e-12) << k;
    }
    EXPECT_DOUBLE_EQ(path.solidus(), 821.);

    // Solid before the eutectic: nothing to release.
    const TabulatedPath lever = TabulatedPath::with_eutectic_release(
        { { 930., 0. }, { 880., 0.6 }, { 850., 1. }, { 840., 1. } }, 821., 0.5, "test");
    EXPECT_DOUBLE_EQ(lever.solidus(), 850.);
    EXPECT_EQ(lever.points().size(), 3u);
  }

  TEST(TabulatedPath, EutecticReleaseNeedsRowsDownToTheInterval)
  {
    try
    {
      TabulatedPath::with_eutectic_release(
          { { 930., 0. }, { 825., 0.8 } }, 821., 0.5, "the micro path");
      FAIL();
    }
    catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("solidification path table of the micro path: the "
                                           "primary solidification must reach down to T_E + "
                                           "interval = 821 + 0.5 K"),
                std::string::npos)
          << e.what();
    }
  }

  /** The Neumann slab (100 cells) with an Al-1Cu-like binary alloy. */
  ThermalParameters
  scheil_slab()
  {
    ThermalParameters p              = test_scenes::neumann_slab(100, 10.);
    p.material.liquidus_temperature  = 930.1;
    p.material.solidus_temperature   = 821.;
    p.material.melting_temperature   = 933.5;
    p.material.partition_coefficient = 0.17;
    p.material.eutectic_interval     = 0.5;
    p.material.solidification_path   = "scheil";
    p.output.probe_points            = { { 0.005, 0.0005 }, { 0.02, 0.0005 } };
    return p;
  }

  struct History
  {
    std::vector<double> fronts;
    std::vector<std::vector<double>> temperatures;
  };

  History
  run(ThermalModel<2> &model)
  {
    History h;
    model.setup();
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          h.fronts.push_back(m.front_position());
          std::vector<double> t;
          for (const ProbeValue &v : m.probe_values())
            t.push_back(v.temperature);
          h.temperatures.push_back(t);
        });
    model.run();
    return h;
  }

  /**
   * A table sampled from the built-in Scheil path every 0.05 K (with rows at
   * its kinks, the top and bottom of the eutectic interval) gives the same
   * slab: the front to 1e-5 relative and the probe temperatures to 2e-3 K.
   * Tight time tolerances (rtol 1e-7), so that what is compared is the path:
   * at the default rtol 1e-5 the two runs take different steps and differ by
   * the time-integration error (front 8e-5, a mushy probe 0.12 K).
   */
  TEST(TabulatedPath, ScheilTableReproducesTheBuiltInScheilPath)
  {
    ThermalParameters p       = scheil_slab();
    p.time.relative_tolerance = 1e-7;
    p.time.absolute_tolerance = 1e-5;
    const auto &m             = p.material;
    const BinaryAlloyPath scheil(BinaryAlloyPath::Rule::scheil,
                                 m.liquidus_temperature,
                                 m.solidus_temperature,
                                 m.melting_temperature,
                                 m.partition_coefficient,
                                 m.eutectic_interval);
    std::vector<PathPoint> table;
    const double bottom = m.solidus_temperature + m.eutectic_interval;
    const unsigned int n =
        static_cast<unsigned int>(std::ceil((m.liquidus_temperature - bottom) / 0.05));
    for (unsigned int k = 0; k <= n; ++k)
    {
      const double t = m.liquidus_temperature - k * (m.liquidus_temperature - bottom) / n;
      table.emplace_back(t, scheil.solid_fraction(t));
    }
    table.emplace_back(m.solidus_temperature, 1.);

    ThermalModel<2> built_in(p, MPI_COMM_SELF);
    ThermalModel<2> tabulated(p, MPI_COMM_SELF, std::make_unique<TabulatedPath>(table, "scheil"));
    const History a = run(built_in), b = run(tabulated);
    ASSERT_EQ(a.fronts.size(), b.fronts.size());
    double worst_front = 0., worst_t = 0.;
    for (std::size_t k = 1; k < a.fronts.size(); ++k)
    {
      worst_front = std::max(worst_front, std::abs(a.fronts[k] - b.fronts[k]) / a.fronts[k]);
      for (std::size_t j = 0; j < a.temperatures[k].size(); ++j)
      {
        worst_t = std::max(worst_t, std::abs(a.temperatures[k][j] - b.temperatures[k][j]));
      }
    }
    std::cout << table.size() << " rows: worst relative front difference " << worst_front
              << ", worst probe temperature difference " << worst_t << " K (front at 10 s "
              << a.fronts.back() << " m)" << std::endl;
    EXPECT_GT(a.fronts.back(), 0.01);
    EXPECT_LT(worst_front, 1e-5);
    EXPECT_LT(worst_t, 2e-3);
  }
} // namespace
