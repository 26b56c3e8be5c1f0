// The classical criteria must not depend on the macro step (issue 13, review):
// the brittle-range strain takes the share of each step spent in the range
// from the thermal model's own steps, the CSC its crossing times within them.
// Before, both sampled g_s at the macro-step ends: on the constrained casting
// with the Scheil path the largest brittle-range strain was 6.36e-4 / 4.65e-4
// / 4.20e-4 at 5 / 2.5 / 1 s steps and the CSC under the feeder 0.041 / 0.020.
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>

#include <macro/geometry/casting_geometry.h>
#include <macro/mechanics/staggered_casting.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;
  using namespace dealii;

  struct Criteria
  {
    /** Cell means of the brittle-range strain (metal cells, 0 elsewhere). */
    std::vector<double> brittle;
    /** Nodal CSC (metal nodes; -1 where not defined). */
    std::vector<double> csc;
    double largest = 0.;
    Point<2> where;
  };

  /** The constrained Scheil casting (examples/cast_constrained_bar.prm) to 200 s (solid at 133 s). */
  Criteria
  run(const double macro_step)
  {
    ThermalParameters p    = test_scenes::scheil_casting(4, 200.);
    p.time.macro_step      = macro_step;
    p.time.output_interval = 200.;

    MechanicsParameters mechanics;
    mechanics.enabled                   = true;
    mechanics.constraints.mould_contact = "ends";
    FeedingParameters feeding;
    ThermalModel<2> thermal(p, MPI_COMM_SELF);
    thermal.setup();
    StaggeredCasting<2> casting(thermal, mechanics, feeding);
    casting.setup();
    casting.advance_to(200.);
    EXPECT_EQ(casting.n_cuts(), 0u);
    Criteria c;
    const auto means =
        casting.mechanics().cell_means([](const MaterialPointState &s) { return s.brittle_strain; });
    c.brittle.assign(means.begin(), means.end());
    const auto &csc = casting.csc().csc();
    for (const auto &cell : thermal.get_dof_handler().active_cell_iterators())
      if (cell->material_id() == material_id::metal)
        for (const unsigned int v : cell->vertex_indices())
          c.csc.push_back(csc(cell->vertex_dof_index(v, 0)));
    std::tie(c.largest, c.where) = casting.mechanics().largest_brittle_strain();
    return c;
  }

  double
  largest_difference(const std::vector<double> &a, const std::vector<double> &b)
  {
    double d = 0.;
    for (unsigned int i = 0; i < a.size(); ++i)
      d = std::max(d, std::abs(a[i] - b[i]));
    return d;
  }

  /** Index of the largest entry. */
  unsigned int
  peak(const std::vector<double> &a)
  {
    return std::max_element(a.begin(), a.end()) - a.begin();
  }

  double
  largest_value(const std::vector<double> &a)
  {
    double d = 0.;
    for (const double v : a)
      d = std::max(d, std::abs(v));
    return d;
  }

  TEST(CriteriaSteps, BrittleRangeStrainAndCscAgreeBetweenFiveAndOneSecondSteps)
  {
    const Criteria coarse = run(5.), fine = run(1.);
    const double scale = largest_value(fine.brittle);
    const double field = largest_difference(coarse.brittle, fine.brittle) / scale;
    double csc_difference = 0., csc_largest = 0.;
    unsigned int n_defined = 0;
    for (unsigned int i = 0; i < fine.csc.size(); ++i)
    {
      EXPECT_EQ(coarse.csc[i] >= 0., fine.csc[i] >= 0.) << "node " << i;
      if (coarse.csc[i] >= 0. && fine.csc[i] >= 0.)
      {
        ++n_defined;
        csc_difference = std::max(csc_difference, std::abs(coarse.csc[i] - fine.csc[i]));
        csc_largest    = std::max(csc_largest, fine.csc[i]);
      }
    }
    const unsigned int hot_spot = peak(coarse.brittle);
    std::cout << "largest brittle-range strain " << coarse.largest << " at (" << coarse.where
              << ") with 5 s steps, " << fine.largest << " at (" << fine.where
              << ") with 1 s; largest cell mean " << coarse.brittle[hot_spot] << " / "
              << fine.brittle[hot_spot] << " in cell " << hot_spot << " / " << peak(fine.brittle)
              << "; field difference " << field << " of its largest; CSC difference "
              << csc_difference << " (largest CSC " << csc_largest << ", " << n_defined
              << " nodes)" << std::endl;
    EXPECT_GT(scale, 1e-5);
    EXPECT_GT(n_defined, fine.csc.size() / 2);
    // Before: the peak moved from the feeder root (0.0405, 0.0105) to
    // (0.0420, 0.0295), the CSC differed by 0.165 (0.0019 now: the thermal
    // model's own tolerance, 1e-5 with rtol 1e-7).
    EXPECT_EQ(peak(coarse.brittle), peak(fine.brittle)) << "the hot spot moved";
    EXPECT_LT(csc_difference, 3e-3);
    // The brittle-range strain itself still carries the mechanics' first-order
    // step error (next test): 27 % at the hot spot with 5 s steps.
    EXPECT_LT(std::abs(coarse.brittle[hot_spot] - fine.brittle[hot_spot]),
              0.35 * fine.brittle[hot_spot]);
  }

  /**
   * The brittle-range strain at the hot spot (the last-to-freeze cell under
   * the feeder) converges with the macro step, at first order or better:
   * successive differences at 2.5, 1.25, 0.625, 0.3125 s shrink by a factor
   * of 1.6 or more each.
   */
  TEST(CriteriaSteps, BrittleRangeStrainConvergesWithTheMacroStep)
  {
    std::vector<Criteria> runs;
    for (const double step : { 5., 2.5, 1.25, 0.625, 0.3125 })
      runs.push_back(run(step));
    const unsigned int hot_spot = peak(runs[0].brittle);
    std::vector<double> differences;
    for (unsigned int r = 1; r + 1 < runs.size(); ++r)
      differences.push_back(std::abs(runs[r].brittle[hot_spot] - runs[r + 1].brittle[hot_spot]));
    std::cout << "hot spot (cell " << hot_spot << ") brittle-range strain";
    for (const auto &r : runs)
      std::cout << ' ' << r.brittle[hot_spot];
    std::cout << "; successive differences from 2.5 s:";
    for (const double d : differences)
      std::cout << ' ' << d;
    std::cout << std::endl;
    for (unsigned int i = 0; i + 1 < differences.size(); ++i)
      EXPECT_GT(differences[i] / differences[i + 1], 1.6) << "pair " << i;
    EXPECT_LT(differences.back(), 0.03 * runs.back().brittle[hot_spot]);
  }
} // namespace
