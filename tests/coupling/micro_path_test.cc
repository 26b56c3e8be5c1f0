// `Solidification path = micro`: the path computed by cooling a Voronoi RVE
// with micro's RveSolidification, handed to the macro thermal model as a
// table. Against the built-in scheil path (D_s = 0), between Scheil and lever
// (D_s > 0), energy balance with it, reproducibility, and bad input.
#include <macro/base/exceptions.h>
#include <macro/material/solidification_path.h>
#include <macro/thermal/thermal_model.h>

#include <micro/solidification/alloy.h>

#include <coupling/solidification/micro_path.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../macro/test_scenes.h"

namespace
{
  using namespace hottear;
  using macro::ThermalModel;
  using macro::ThermalParameters;

  /** Al-1 wt% Cu as micro's defaults: T_m 933.5 K, liquidus 930.1 K, eutectic 821 K, k 0.17. */
  macro::ThermalParameters::Material
  al_cu(ThermalParameters::Material m = {})
  {
    m.liquidus_temperature  = 930.1;
    m.solidus_temperature   = 821.;
    m.melting_temperature   = 933.5;
    m.partition_coefficient = 0.17;
    m.eutectic_interval     = 0.5;
    return m;
  }

  macro::BinaryAlloyPath
  binary_path(const macro::BinaryAlloyPath::Rule rule, const ThermalParameters::Material &m)
  {
    return macro::BinaryAlloyPath(rule,
                                  m.liquidus_temperature,
                                  m.solidus_temperature,
                                  m.melting_temperature,
                                  m.partition_coefficient,
                                  m.eutectic_interval);
  }

  coupling::MicroPathParameters
  small_rve(const double solid_diffusivity)
  {
    coupling::MicroPathParameters p;
    p.n_grains          = 20;
    p.solid_diffusivity = solid_diffusivity;
    return p;
  }

  /** The liquid Scheil's rule leaves at T_E (micro's closed form just above T_E). */
  double
  scheil_eutectic_fraction(const ThermalParameters::Material &m)
  {
    return 1. -
           micro::scheil_solid_fraction(coupling::micro_alloy(m, {}), m.solidus_temperature + 1e-9);
  }

  /** Largest |g_micro - g_reference| at the micro table's rows. */
  double
  worst_fraction_difference(const macro::TabulatedPath &path,
                            const macro::SolidificationPath &reference)
  {
    double worst = 0.;
    for (const auto &[t, g] : path.points())
      worst = std::max(worst, std::abs(g - reference.solid_fraction(t)));
    return worst;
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
          for (const auto &v : m.probe_values())
            t.push_back(v.temperature);
          h.temperatures.push_back(t);
        });
    model.run();
    return h;
  }

  /**
   * With D_s = 0 every triangle of the RVE follows Scheil's rule, so the
   * micro path is the built-in scheil path up to micro's time stepping and
   * the table's linear interpolation: g_s within 1e-3 at every row, the
   * eutectic fraction within 0.2 %, and the slab's front within 1e-4 and its
   * probe temperatures within 0.02 K.
   */
  TEST(MicroPath, ZeroSolidDiffusivityMatchesTheScheilPath)
  {
    ThermalParameters p   = macro::test_scenes::neumann_slab(100, 10.);
    p.material            = al_cu(p.material);
    p.output.probe_points = { { 0.005, 0.0005 }, { 0.02, 0.0005 } };
    // Tight time tolerances, so that the paths are compared and not the
    // steps (at rtol 1e-5 two runs differ by ~0.1 K in the mush).
    p.time.relative_tolerance = 1e-7;
    p.time.absolute_tolerance = 1e-5;
    const coupling::MicroPathResult result =
        coupling::compute_micro_path(p.material, small_rve(0.));
    auto path                    = coupling::make_micro_path(result, p.material);
    const auto scheil            = binary_path(macro::BinaryAlloyPath::Rule::scheil, p.material);
    const double worst_g         = worst_fraction_difference(*path, scheil);
    const double scheil_eutectic = scheil_eutectic_fraction(p.material);
    std::cout << path->points().size() << " rows in " << result.wall_seconds
              << " s; eutectic fraction " << result.eutectic_fraction << " (Scheil "
              << scheil_eutectic << "); worst |g_s - g_scheil| = " << worst_g << std::endl;
    EXPECT_NEAR(result.eutectic_fraction, scheil_eutectic, 2e-3 * scheil_eutectic);
    EXPECT_LT(worst_g, 1e-3);
    EXPECT_DOUBLE_EQ(path->liquidus(), 930.1);
    EXPECT_DOUBLE_EQ(path->solidus(), 821.);

    p.material.solidification_path = "scheil";
    ThermalModel<2> built_in(p, MPI_COMM_SELF);
    p.material.solidification_path = "micro";
    ThermalModel<2> micro_model(p, MPI_COMM_SELF, std::move(path));
    const History a = run(built_in), b = run(micro_model);
    ASSERT_EQ(a.fronts.size(), b.fronts.size());
    double worst_front = 0., worst_t = 0.;
    for (std::size_t k = 1; k < a.fronts.size(); ++k)
    {
      worst_front = std::max(worst_front, std::abs(a.fronts[k] - b.fronts[k]) / a.fronts[k]);
      for (std::size_t j = 0; j < a.temperatures[k].size(); ++j)
        worst_t = std::max(worst_t, std::abs(a.temperatures[k][j] - b.temperatures[k][j]));
    }
    std::cout << "slab: worst relative front difference " << worst_front
              << ", worst probe temperature difference " << worst_t << " K" << std::endl;
    EXPECT_LT(worst_front, 1e-4);
    EXPECT_LT(worst_t, 0.02);
  }

  /** Back-diffusion: more solid than Scheil, less than lever, and less eutectic. */
  TEST(MicroPath, BackDiffusionLiesBetweenScheilAndLever)
  {
    const auto material                    = al_cu();
    coupling::MicroPathParameters slow     = small_rve(3e-13);
    slow.cooling_rate                      = 0.1;
    const coupling::MicroPathResult result = coupling::compute_micro_path(material, slow);
    const auto path                        = coupling::make_micro_path(result, material);
    const auto scheil   = binary_path(macro::BinaryAlloyPath::Rule::scheil, material);
    const auto lever    = binary_path(macro::BinaryAlloyPath::Rule::lever, material);
    double above_scheil = 0.;
    for (const auto &[t, g] : path->points())
    {
      EXPECT_GE(g, scheil.solid_fraction(t) - 2e-3) << t;
      EXPECT_LE(g, lever.solid_fraction(t) + 2e-3) << t;
      above_scheil = std::max(above_scheil, g - scheil.solid_fraction(t));
    }
    const double scheil_eutectic = scheil_eutectic_fraction(material);
    std::cout << "0.1 K/s, D_s = 3e-13: eutectic fraction " << result.eutectic_fraction
              << " (Scheil " << scheil_eutectic << "), largest g_s - g_scheil " << above_scheil
              << ", " << path->points().size() << " rows, " << result.wall_seconds << " s"
              << std::endl;
    EXPECT_LT(result.eutectic_fraction, scheil_eutectic);
    EXPECT_GT(above_scheil, 1e-3);
  }

  TEST(MicroPath, SameSeedGivesTheSameTable)
  {
    const auto material = al_cu();
    const auto a        = coupling::make_micro_path(
        coupling::compute_micro_path(material, small_rve(3e-13)), material);
    const auto b = coupling::make_micro_path(
        coupling::compute_micro_path(material, small_rve(3e-13)), material);
    EXPECT_EQ(a->points(), b->points());
  }

  /** energy.csv's check with the micro path: E(t) - E(0) = W(t) at every output step. */
  TEST(MicroPath, EnergyBalanceHoldsOnTheCasting)
  {
    ThermalParameters p            = macro::test_scenes::casting(2, 200.);
    p.material                     = al_cu(p.material);
    p.material.solidification_path = "micro";
    ThermalModel<2> model(
        p,
        MPI_COMM_SELF,
        coupling::make_micro_path(coupling::compute_micro_path(p.material, small_rve(3e-13)),
                                  p.material));
    model.setup();
    double initial = 0., worst = 0., largest = 0., solid = 0.;
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          if (m.time() == 0.)
            initial = m.total_enthalpy();
          largest = std::max(largest, std::abs(m.heat_received()));
          worst   = std::max(worst, std::abs(m.total_enthalpy() - initial - m.heat_received()));
          solid   = m.solid_volume();
        });
    model.run();
    std::cout << "largest |W| " << largest << " J/m, worst imbalance " << worst
              << " J/m, solid volume " << solid << " m^2; " << model.statistics().summary()
              << std::endl;
    EXPECT_GT(solid, 0.);
    EXPECT_LT(worst, 1e-9 * largest);
  }

  void
  expect_error(const ThermalParameters::Material &material,
               const coupling::MicroPathParameters &parameters,
               const std::string &expected)
  {
    try
    {
      coupling::compute_micro_path(material, parameters);
      FAIL() << "no error; expected: " << expected;
    }
    catch (const macro::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }

  TEST(MicroPath, BadEntriesAreNamed)
  {
    const auto material = al_cu();
    auto p              = small_rve(3e-13);
    p.temperature_step  = 1.;
    expect_error(material,
                 p,
                 "Material/Solidification path = micro: Micro path/Temperature step = 1 K: it "
                 "must be positive and at most Material/Eutectic interval = 0.5 K");
    p              = small_rve(3e-13);
    p.cooling_rate = 0.;
    expect_error(material, p, "Micro path/Cooling rate = 0: it must be positive (K/s");
    auto hot                = material;
    hot.melting_temperature = 920.;
    expect_error(hot, small_rve(0.), "Material/Melting temperature = 920: the micro path needs");
  }

  /** A failure inside micro comes out as an InputError naming the path and micro's message. */
  TEST(MicroPath, FailureInsideMicroIsReported)
  {
    auto p       = small_rve(3e-13);
    p.grid_cells = 1; // below micro's minimum of 2 (the scene's pattern refuses it earlier)
    expect_error(al_cu(), p, "Material/Solidification path = micro: micro refused the RVE (");
  }
} // namespace
