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
    return {m.density,
            m.specific_heat,
            m.thermal_conductivity,
            m.latent_heat,
            0.5 * (m.liquidus_temperature + m.solidus_temperature),
            p.boundary.left_temperature,
            p.initial.temperature};
  }

  TEST(Neumann, FrontWithinTwoPercentOnceItHasMovedFiveCells)
  {
    const ThermalParameters p = test_scenes::neumann_slab(100, 10.);
    const auto              exact = exact_for(p);
    const double            cell  = p.geometry.length / p.geometry.cells_along_length;
    ThermalModel<2>         model(p, MPI_COMM_SELF);
    model.setup();
    unsigned int n_checked = 0;
    double       worst     = 0.;
    model.add_observer([&](const ThermalModel<2> &m) {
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
    model.add_observer([&](const ThermalModel<2> &m) {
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
