// Verification: the two-phase Neumann solution (docs/macro.md, "Verification").
#include <deal.II/base/mpi.h>

#include <macro/thermal/thermal_model.h>
#include <macro/verification/neumann_solution.h>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;

  verification::NeumannSolution
  exact_for(const ThermalParameters &p)
  {
    const auto &m = p.material;
    return { m.density,
             m.specific_heat,
             m.thermal_conductivity,
             m.latent_heat,
             0.5 * (m.liquidus_temperature + m.solidus_temperature),
             p.boundary.left_temperature,
             p.initial.temperature };
  }

  TEST(Neumann, FrontWithinTwoPercentOnceItHasMovedFiveCells)
  {
    const ThermalParameters p = test_scenes::neumann_slab(100, 10.);
    const auto exact          = exact_for(p);
    const double cell         = p.geometry.length / p.geometry.cells_along_length;
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    unsigned int n_checked = 0;
    double worst           = 0.;
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          const double front = m.front_position();
          const double x     = exact.front_position(m.time());
          if (x > 5. * cell)
          {
            worst = std::max(worst, std::abs(front - x) / x);
            ++n_checked;
          }
        });
    model.run();
    std::cout << "lambda = " << exact.front_constant() << ", worst relative front error = " << worst
              << ", " << model.statistics().summary() << std::endl;
    EXPECT_GE(n_checked, 5u);
    EXPECT_LT(worst, 0.02);
  }
} // namespace

namespace
{
  /**
   * Enthalpy change = heat that entered through the boundary, at every output
   * step, to a small multiple of the time-integration tolerance.
   */
  void
  check_energy_balance(const ThermalParameters &p, const double relative_bound)
  {
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    double initial = 0., worst = 0., largest_flow = 0.;
    unsigned int n_steps = 0;
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          if (m.time() == 0.)
            initial = m.total_enthalpy();
          const double change = m.total_enthalpy() - initial;
          largest_flow        = std::max(largest_flow, std::abs(m.heat_received()));
          worst               = std::max(worst, std::abs(change - m.heat_received()));
          ++n_steps;
        });
    model.run();
    std::cout << "largest |heat received| = " << largest_flow << " J/m, worst imbalance = " << worst
              << " J/m (relative " << worst / largest_flow << ")" << std::endl;
    EXPECT_EQ(n_steps, 11u);
    EXPECT_GT(largest_flow, 0.);
    EXPECT_LT(worst, relative_bound * largest_flow);
  }

  TEST(EnergyBalance, SlabWithFixedTemperatureSide)
  {
    check_energy_balance(test_scenes::neumann_slab(50, 10.), 1e-9);
  }

  TEST(EnergyBalance, CastingInMouldWithHeatTransfer)
  {
    check_energy_balance(test_scenes::casting(2, 200.), 1e-9);
  }
} // namespace

namespace
{
  /**
   * In the solid behind the front the Neumann solution is
   * T = T_w + (T_m - T_w) erf(eta)/erf(lambda), eta = x / (2 sqrt(alpha t)):
   * the isotherm through x moves at x / (2 t), and -dT/dt and |dT/dx| follow
   * in closed form. The probes must report them.
   */
  TEST(Neumann, ProbeCoolingRateGradientAndIsothermVelocityBehindTheFront)
  {
    ThermalParameters p   = test_scenes::neumann_slab(200, 10.);
    p.output.probe_points = { { 0.005, 0.00025 }, { 0.01, 0.00025 } };
    const auto exact      = exact_for(p);
    const double alpha    = 100. / 2.7e6;
    const double lambda   = exact.front_constant();
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    double worst_t = 0., worst_rate = 0., worst_gradient = 0., worst_velocity = 0.;
    unsigned int n_checked = 0;
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          const double t = m.time();
          if (t < 4.)
            return;
          const auto values = m.probe_values();
          for (unsigned int i = 0; i < values.size(); ++i)
          {
            const double x   = p.output.probe_points[i][0];
            const double eta = x / (2. * std::sqrt(alpha * t));
            const double slope =
                (900. - 300.) / std::erf(lambda) * 2. / std::sqrt(M_PI) * std::exp(-eta * eta);
            const double gradient = slope / (2. * std::sqrt(alpha * t));
            const double rate     = slope * eta / (2. * t);
            worst_t = std::max(worst_t, std::abs(values[i].temperature - exact.temperature(x, t)));
            worst_rate     = std::max(worst_rate, std::abs(values[i].cooling_rate - rate) / rate);
            worst_gradient = std::max(worst_gradient,
                                      std::abs(values[i].thermal_gradient - gradient) / gradient);
            worst_velocity =
                std::max(worst_velocity,
                         std::abs(values[i].isotherm_velocity - x / (2. * t)) / (x / (2. * t)));
            ++n_checked;
          }
        });
    model.run();
    std::cout << "worst |T - T_exact| = " << worst_t << " K, relative errors: cooling rate "
              << worst_rate << ", gradient " << worst_gradient << ", isotherm velocity "
              << worst_velocity << std::endl;
    EXPECT_EQ(n_checked, 14u);
    EXPECT_LT(worst_t, 2.);
    EXPECT_LT(worst_rate, 0.06);
    EXPECT_LT(worst_gradient, 0.05);
    EXPECT_LT(worst_velocity, 0.05);
  }

  /** The same slab in 3-D (one cell across y and z): the dim = 3 path. */
  TEST(Neumann, ThreeDimensionalSlabFrontWithinTwoPercent)
  {
    ThermalParameters p  = test_scenes::neumann_slab(50, 10.);
    p.geometry.dimension = 3;
    p.geometry.depth     = p.geometry.width;
    const auto exact     = exact_for(p);
    ThermalModel<3> model(p, MPI_COMM_SELF);
    model.setup();
    double worst = 0.;
    model.add_observer(
        [&](const ThermalModel<3> &m)
        {
          const double x = exact.front_position(m.time());
          if (x > 5. * p.geometry.length / p.geometry.cells_along_length)
            worst = std::max(worst, std::abs(m.front_position() - x) / x);
        });
    model.run();
    std::cout << "3-D: worst relative front error " << worst << std::endl;
    EXPECT_EQ(model.get_triangulation().n_global_active_cells(), 50u);
    EXPECT_LT(worst, 0.02);
  }
} // namespace
