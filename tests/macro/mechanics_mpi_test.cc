// 1 rank = 2 ranks for the staggered thermo-mechanics and feeding (issue 13):
// the constrained casting on a distributed mesh (mpirun -np 2) against the
// same run on MPI_COMM_SELF.
#include <deal.II/base/mpi.h>

#include <macro/mechanics/staggered_casting.h>

#include <gtest/gtest.h>

#include <array>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;

  struct History
  {
    std::vector<double> values;
    double largest_brittle = 0.;
    unsigned int n_owned_cells = 0;
  };

  History
  run(const MPI_Comm communicator)
  {
    ThermalParameters p       = test_scenes::casting(2, 120.);
    p.time.macro_step         = 10.;
    p.time.output_interval    = 20.;
    p.time.relative_tolerance = 1e-7;
    p.time.absolute_tolerance = 1e-5;
    MechanicsParameters mechanics;
    mechanics.enabled                   = true;
    mechanics.constraints.mould_contact = "ends";
    FeedingParameters feeding;
    feeding.enabled = true;
    ThermalModel<2> thermal(p, communicator);
    thermal.setup();
    StaggeredCasting<2> casting(thermal, mechanics, feeding);
    casting.setup();
    History h;
    h.n_owned_cells = thermal.get_triangulation().n_locally_owned_active_cells();
    for (unsigned int k = 1; k <= 12; ++k)
    {
      casting.advance_to(10. * k);
      for (const auto &probe : casting.mechanics().probe_values())
        for (const double v : { probe.strain_rate[0][0], probe.strain_rate[1][1],
                                probe.strain_rate[0][1], probe.stress[0][0] })
          h.values.push_back(v);
    }
    h.largest_brittle = casting.mechanics().largest_brittle_strain().first;
    // The pressure field's extremes (collective).
    h.values.push_back(casting.feeding()->pressure().min());
    h.values.push_back(casting.feeding()->pressure().max());
    return h;
  }

  TEST(Parallel, MechanicsTwoRanksMatchOneRank)
  {
    const History serial   = run(MPI_COMM_SELF);
    const History parallel = run(MPI_COMM_WORLD);
    if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
    {
      EXPECT_LT(parallel.n_owned_cells, serial.n_owned_cells) << "the mesh is not distributed";
    }
    ASSERT_EQ(serial.values.size(), parallel.values.size());
    // Differences relative to the largest magnitude of each quantity (strain
    // rates xx, yy, xy and stress xx at the probes; the pressure extremes).
    const unsigned int n_probe_values = serial.values.size() - 2;
    std::array<double, 5> scale{}, difference{};
    for (unsigned int i = 0; i < serial.values.size(); ++i)
    {
      const unsigned int group = i < n_probe_values ? i % 4 : 4;
      scale[group]      = std::max(scale[group], std::abs(serial.values[i]));
      difference[group] = std::max(difference[group], std::abs(serial.values[i] - parallel.values[i]));
    }
    double worst = 0.;
    for (unsigned int g = 0; g < 5; ++g)
    {
      EXPECT_GT(scale[g], 0.) << "quantity " << g;
      worst = std::max(worst, difference[g] / scale[g]);
    }
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "worst relative difference " << worst << ", largest brittle strain "
                << serial.largest_brittle << " / " << parallel.largest_brittle << std::endl;
    // The thermal model itself agrees to about 1e-7 relative between 1 and 2 ranks.
    EXPECT_LT(worst, 1e-5);
    EXPECT_NEAR(serial.largest_brittle, parallel.largest_brittle,
                1e-5 * std::abs(serial.largest_brittle) + 1e-14);
  }
} // namespace
