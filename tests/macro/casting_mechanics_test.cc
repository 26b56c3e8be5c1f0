// The constrained casting (issue 13): the bar with its feeder, held by the
// mould at both ends, solidified with the staggered thermo-mechanics. Its
// largest brittle-range strain must lie in the last-to-freeze zone, and that
// zone must be in tension.
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>

#include <macro/geometry/casting_geometry.h>
#include <macro/mechanics/staggered_casting.h>

#include <gtest/gtest.h>

#include <algorithm>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;
  using namespace dealii;

  TEST(CastingMechanics, LargestBrittleRangeStrainLiesInTheLastToFreezeZone)
  {
    ThermalParameters p    = test_scenes::casting(4, 200.);
    p.time.macro_step      = 5.;
    p.time.output_interval = 20.;
    MechanicsParameters mechanics;
    mechanics.enabled                   = true;
    mechanics.constraints.mould_contact = "ends";
    FeedingParameters feeding;
    feeding.enabled = true;
    ThermalModel<2> thermal(p, MPI_COMM_WORLD);
    thermal.setup();
    StaggeredCasting<2> casting(thermal, mechanics, feeding);
    casting.setup();
    casting.advance_to(200.);
    ASSERT_EQ(casting.n_cuts(), 0u);

    // The metal has solidified: every metal node has a solidus time.
    const auto &solidus = thermal.solidification_time(false);
    std::vector<double> times;
    for (const auto &cell : thermal.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
        for (const unsigned int v : cell->vertex_indices())
          times.push_back(solidus(cell->vertex_dof_index(v, 0)));
    ASSERT_GE(*std::min_element(times.begin(), times.end()), 0.) << "not all solid at 200 s";
    std::sort(times.begin(), times.end());

    // Solidus time at the point of the largest brittle-range strain.
    const auto [largest, where] = casting.mechanics().largest_brittle_strain();
    const MappingQ1<2> mapping;
    const auto found = GridTools::find_active_cell_around_point(mapping, thermal.get_dof_handler(), where);
    const Quadrature<2> at_point(GeometryInfo<2>::project_to_unit_cell(found.second));
    FEValues<2> values(thermal.get_fe(), at_point, update_values);
    values.reinit(found.first);
    std::vector<double> t_s(1);
    values.get_function_values(solidus, t_s);
    const double rank = double(std::lower_bound(times.begin(), times.end(), t_s[0]) - times.begin()) /
                        times.size();
    std::cout << "largest brittle-range strain " << largest << " at (" << where
              << "), solidus time " << t_s[0] << " s, later than " << 100. * rank
              << " % of the metal nodes (last node solid at " << times.back() << " s)"
              << std::endl;
    EXPECT_GT(largest, 1e-5);
    EXPECT_GE(rank, 0.8) << "the largest brittle-range strain is not where the metal froze last";

    // The last-to-freeze zone under the feeder is pulled along the bar.
    const auto probes = casting.mechanics().probe_values();
    std::cout << "bar centre under the feeder: stress_xx " << probes[0].stress[0][0]
              << " Pa; near the end: " << probes[1].stress[0][0] << " Pa" << std::endl;
    EXPECT_GT(probes[0].stress[0][0], 0.);
  }
} // namespace
