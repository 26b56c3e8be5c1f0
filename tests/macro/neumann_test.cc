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
