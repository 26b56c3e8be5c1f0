// 1 rank = 2 ranks: the casting in its mould on a distributed mesh (run with
// mpirun -np 2) against the same scene on MPI_COMM_SELF on every rank.
#include <deal.II/base/mpi.h>

#include <macro/thermal/thermal_model.h>

#include <gtest/gtest.h>

#include "step_compare.h"
#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;

  struct History
  {
    std::vector<double> times, enthalpy, solid;
    std::vector<std::pair<double, double>> probes;
    unsigned int n_owned_cells = 0;
  };

  History
  run(const ThermalParameters &p, const MPI_Comm communicator)
  {
    ThermalModel<2> model(p, communicator);
    model.setup();
    History h;
    h.n_owned_cells = model.get_triangulation().n_locally_owned_active_cells();
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          h.times.push_back(m.time());
          h.enthalpy.push_back(m.total_enthalpy());
          h.solid.push_back(m.solid_volume());
          for (const auto &value : m.probe_values())
            h.probes.emplace_back(value.temperature, value.solid_fraction);
        });
    model.run();
    return h;
  }

  TEST(Parallel, TwoRanksMatchOneRank)
  {
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    ThermalParameters p        = test_scenes::casting(2, 100.);
    p.time.relative_tolerance  = 1e-7;
    p.time.absolute_tolerance  = 1e-5;
    const History serial       = run(p, MPI_COMM_SELF);
    const History parallel     = run(p, MPI_COMM_WORLD);
    if (n_ranks > 1)
    {
      EXPECT_LT(parallel.n_owned_cells, serial.n_owned_cells) << "the mesh is not distributed";
    }
    ASSERT_EQ(serial.times.size(), parallel.times.size());
    ASSERT_EQ(serial.probes.size(), parallel.probes.size());
    double worst_temperature = 0., worst_solid = 0.;
    for (unsigned int i = 0; i < serial.times.size(); ++i)
    {
      EXPECT_DOUBLE_EQ(serial.times[i], parallel.times[i]);
      EXPECT_NEAR(serial.enthalpy[i], parallel.enthalpy[i], 1e-7 * std::abs(serial.enthalpy[i]));
      worst_solid = std::max(worst_solid, std::abs(serial.solid[i] - parallel.solid[i]));
    }
    for (unsigned int i = 0; i < serial.probes.size(); ++i)
      worst_temperature =
          std::max(worst_temperature, std::abs(serial.probes[i].first - parallel.probes[i].first));
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << n_ranks << " ranks: worst probe temperature difference " << worst_temperature
                << " K, worst solid volume difference " << worst_solid << " m^2" << std::endl;
    EXPECT_LT(worst_temperature, 1e-3);
    EXPECT_LT(worst_solid, 1e-9);
    // The run must actually solidify something for the comparison to mean anything.
    EXPECT_GT(serial.solid.back(), 0.);
  }

  // Reject + restore + redo = not rejecting, bit for bit, on the
  // distributed mesh (each macro step first tried with twice the step).
  TEST(Parallel, RejectRestoreRedoEqualsNotRejectingBitwise)
  {
    const ThermalParameters p = test_scenes::scheil_casting(2, 100.);
    ThermalModel<2> straight(p, MPI_COMM_WORLD);
    straight.setup();
    ThermalModel<2> rejecting(p, MPI_COMM_WORLD);
    rejecting.setup();
    for (unsigned int k = 1; k <= 10; ++k)
    {
      straight.advance_to(10. * k);
      const ThermalState saved = rejecting.save_state();
      rejecting.advance_to(10. * k + 10.);
      rejecting.restore_state(saved);
      rejecting.advance_to(10. * k);
      ASSERT_EQ(test_scenes::n_bitwise_differences(straight.save_state(), rejecting.save_state()),
                0u)
          << "after the redo of step " << k;
    }
    EXPECT_GT(straight.save_state().liquidus_time.max(), 0.);
  }
} // namespace
