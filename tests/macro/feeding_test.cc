// Darcy feeding and the classical criteria against closed forms (issue 13):
// 1-D Darcy flow, RDG's pressure drop of a steady front, cut-off pockets,
// Clyne-Davies' CSC.
#include <deal.II/fe/fe_system.h>
#include <deal.II/numerics/vector_tools.h>

#include <macro/base/exceptions.h>
#include <macro/criteria/csc_tracker.h>
#include <macro/feeding/darcy_feeding.h>

#include <gtest/gtest.h>

#include <cmath>

#include "prescribed_fields.h"

namespace
{
  using namespace hottear::macro;
  using namespace dealii;
  using Fields = test_fields::PrescribedFields<2>;

  FeedingParameters
  feeding_parameters()
  {
    FeedingParameters p;
    p.enabled = true;
    return p;
  }

  /** Largest |drop(x) - expected(x)| over owned nodes, and the largest |expected|. */
  template <typename F>
  std::pair<double, double>
  nodal_error(const Fields &fields, const DarcyFeeding<2>::Vector &drop, const F &expected)
  {
    double worst = 0., scale = 0.;
    for (const auto &cell : fields.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
        {
          const double e = expected(cell->vertex(v));
          worst = std::max(worst, std::abs(drop(cell->vertex_dof_index(v, 0)) - e));
          scale = std::max(scale, std::abs(e));
        }
    return { Utilities::MPI::max(worst, MPI_COMM_WORLD), Utilities::MPI::max(scale, MPI_COMM_WORLD) };
  }

  TEST(Feeding, OneDimensionalDarcyFlowMatchesTheClosedForm)
  {
    const double L = 0.1, gs = 0.5, rate = 0.01;
    Fields fields(L, 0.01, 40, 4);
    FeedingParameters p  = feeding_parameters();
    p.feeder_boundary_id = 0; // fed from x = 0, closed elsewhere
    DarcyFeeding<2> feeding(p, fields.triangulation, fields.dof_handler);
    feeding.setup();
    feeding.solve(fields.constant(gs), fields.constant(rate), nullptr, nullptr);
    // (K/mu) q'' = beta dg_s/dt, q(0) = 0, q'(L) = 0: drop = S mu / K (L x - x^2 / 2).
    const double K = KozenyCarman<2>(p.permeability_length, p.kozeny_carman_constant).scalar(gs);
    const double S = p.shrinkage * rate;
    const auto [error, scale] = nodal_error(fields, feeding.pressure_drop(), [&](const Point<2> &x) {
      return S * p.liquid_viscosity / K * (L * x[0] - 0.5 * x[0] * x[0]);
    });
    EXPECT_GT(scale, 0.);
    EXPECT_LT(error, 1e-9 * scale);
    EXPECT_EQ(feeding.n_cut_off_nodes(), 0u);
  }

  /**
   * The deformation term of the mush's mass balance (docs/theory.md, F1):
   * (1 + beta g_s)(div v_s - tr eps_th'). Uniform g_s, no shrinkage, the
   * solid stretched along the bar, v_s = (r x, 0), while it contracts
   * thermally at tr eps_th' = c: (K/mu) q'' = (1 + beta g_s)(r - c), q(0) =
   * 0, q'(L) = 0. Before, the term was div v_s alone: drop r mu/K (L x -
   * x^2/2), 0.69 of the closed form here (the thermal contraction counted
   * as volume to feed, the solid's density ignored).
   */
  /** v = (r x, 0). */
  struct Stretch : Function<2>
  {
    explicit Stretch(const double rate)
        : Function<2>(2), rate(rate)
    {
    }
    double
    value(const Point<2> &x, const unsigned int component) const override
    {
      return component == 0 ? rate * x[0] : 0.;
    }
    double rate;
  };

  TEST(Feeding, DeformationTermIsTheMushMassBalance)
  {
    const double L = 0.1, gs = 0.5, r = 1e-3, c = -4e-4;
    Fields fields(L, 0.01, 40, 4);
    FeedingParameters p  = feeding_parameters();
    p.feeder_boundary_id = 0;
    const FESystem<2> vector_fe(FE_Q<2>(1), 2);
    DoFHandler<2> velocity_dofs(fields.triangulation);
    velocity_dofs.distribute_dofs(vector_fe);
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(velocity_dofs, relevant);
    const auto velocity_field = [&](const double rate) {
      DarcyFeeding<2>::Vector owned(velocity_dofs.locally_owned_dofs(), MPI_COMM_WORLD);
      VectorTools::interpolate(velocity_dofs, Stretch(rate), owned);
      DarcyFeeding<2>::Vector ghosted(velocity_dofs.locally_owned_dofs(), relevant, MPI_COMM_WORLD);
      ghosted = owned;
      return ghosted;
    };
    const auto stretched = velocity_field(r), contracting = velocity_field(c);
    const double K = KozenyCarman<2>(p.permeability_length, p.kozeny_carman_constant).scalar(gs);
    const double S = (1. + p.shrinkage * gs) * (r - c);

    DarcyFeeding<2> feeding(p, fields.triangulation, fields.dof_handler);
    feeding.setup();
    feeding.set_thermal_strain_rate([c](const auto &, const unsigned int) { return c; });
    feeding.solve(fields.constant(gs), fields.constant(0.), &velocity_dofs, &stretched);
    const auto [error, scale] = nodal_error(fields, feeding.pressure_drop(), [&](const Point<2> &x) {
      return S * p.liquid_viscosity / K * (L * x[0] - 0.5 * x[0] * x[0]);
    });
    EXPECT_GT(scale, 0.);
    EXPECT_LT(error, 1e-9 * scale);

    // Free thermal contraction (div v_s = tr eps_th') needs no feeding.
    feeding.solve(fields.constant(gs), fields.constant(0.), &velocity_dofs, &contracting);
    const double rest =
        nodal_error(fields, feeding.pressure_drop(), [](const Point<2> &) { return 0.; }).first;
    EXPECT_LT(rest, 1e-12 * scale);
  }

  /**
   * A steady front in 1-D: g_s = 1 - x/L (solid at x = 0, liquid fed at x =
   * L), moving at v: dg_s/dt = v / L. Feeding stops at g_s = 0.9 (x_c = L/10)
   * with no flux there, so (K/mu) q' = beta v/L (x - x_c) and RDG's shrinkage
   * drop is the integral dp = mu beta v/L int_{x_c}^{L} (x - x_c) / K(g_s(x)) dx.
   */
  double
  rdg_drop_by_hand(const FeedingParameters &p, const double L, const double v)
  {
    const KozenyCarman<2> K(p.permeability_length, p.kozeny_carman_constant);
    const double xc = 0.1 * L;
    const unsigned int n = 200000; // Simpson
    const double h = (L - xc) / n;
    double sum = 0.;
    for (unsigned int i = 0; i <= n; ++i)
    {
      const double x = xc + i * h;
      const double w = (i == 0 || i == n) ? 1. : (i % 2 ? 4. : 2.);
      sum += w * (x - xc) / K.scalar(1. - x / L);
    }
    return p.liquid_viscosity * p.shrinkage * v / L * sum * h / 3.;
  }

  double
  rdg_drop_by_fe(const FeedingParameters &p, const double L, const double v, const unsigned int cells)
  {
    Fields fields(L, L / cells, cells, 1);
    DarcyFeeding<2> feeding(p, fields.triangulation, fields.dof_handler);
    feeding.setup();
    feeding.solve(fields.field([&](const Point<2> &x) { return 1. - x[0] / L; }),
                  fields.constant(v / L),
                  nullptr,
                  nullptr);
    // The drop at the root x_c = L/10 (a node of every mesh used here).
    double drop = -1e300;
    for (const auto &cell : fields.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          if (std::abs(cell->vertex(v)[0] - 0.1 * L) < 1e-9 * L)
            drop = std::max(drop, feeding.pressure_drop()(cell->vertex_dof_index(v, 0)));
    return Utilities::MPI::max(drop, MPI_COMM_WORLD);
  }

  TEST(Feeding, RdgPressureDropOfASteadyFrontMatchesItsIntegral)
  {
    FeedingParameters p     = feeding_parameters();
    p.feeder_boundary_id    = 1;
    p.closed_solid_fraction = 0.9;
    const double L = 0.01, v = 1e-4;
    const double exact = rdg_drop_by_hand(p, L, v);
    const double coarse = rdg_drop_by_fe(p, L, v, 100), fine = rdg_drop_by_fe(p, L, v, 200);
    const double error_coarse = std::abs(coarse - exact) / exact,
                 error_fine   = std::abs(fine - exact) / exact;
    std::cout << "RDG drop by hand " << exact << " Pa; FE 100 cells " << coarse << " (rel. error "
              << error_coarse << "), 200 cells " << fine << " (" << error_fine << ")" << std::endl;
    EXPECT_GT(exact, 0.);
    EXPECT_LT(error_fine, 2e-3);
    // Second order in h.
    EXPECT_GT(error_coarse / error_fine, 3.5);
  }

  TEST(Feeding, LiquidCutOffFromTheFeederIsDetectedAndSetToCavitation)
  {
    // Solid band at x in [0.4, 0.6] L cuts the liquid at x > 0.6 L off the feeder at x = 0.
    const double L = 0.1;
    Fields fields(L, 0.01, 50, 2);
    FeedingParameters p  = feeding_parameters();
    p.feeder_boundary_id = 0;
    DarcyFeeding<2> feeding(p, fields.triangulation, fields.dof_handler);
    feeding.setup();
    const auto gs = fields.field(
        [&](const Point<2> &x) { return (x[0] > 0.399 * L && x[0] < 0.601 * L) ? 1. : 0.5; });
    feeding.solve(gs, fields.constant(0.01), nullptr, nullptr);
    // Nodes at x >= 0.6 L (the first one is a node of an open cut-off cell):
    // 21 columns of 3 nodes; the cut-off cells fill [0.6 L, L].
    EXPECT_EQ(feeding.n_cut_off_nodes(), 21u * 3u);
    EXPECT_NEAR(feeding.cut_off_volume(), 0.4 * L * 0.01, 1e-12);
    for (const auto i : fields.owned)
      if (feeding.node_state()(i) == feeding_state::cut_off)
        EXPECT_DOUBLE_EQ(feeding.pressure()(i), p.cavitation_pressure);
  }

  TEST(Feeding, MissingFeederBoundaryIdIsRefused)
  {
    Fields fields(0.1, 0.01, 10, 2);
    FeedingParameters p  = feeding_parameters();
    p.feeder_boundary_id = 7;
    DarcyFeeding<2> feeding(p, fields.triangulation, fields.dof_handler);
    try
    {
      feeding.setup();
      FAIL() << "no error";
    }
    catch (const InputError &error)
    {
      EXPECT_STREQ(error.what(),
                   "Feeding/Feeder boundary id = 7: no face of the metal's boundary has this id "
                   "(the metal's boundary ids are 0, 1, 2, 3)");
    }
  }

  TEST(Criteria, CscOfAConstantCoolingRateIsTheRatioOfFractionIntervals)
  {
    // g_s rising linearly in time at a rate varying along x: the CSC is
    // (0.99 - 0.90) / (0.90 - 0.40) = 0.18 everywhere, whatever the rate.
    Fields fields(0.1, 0.01, 10, 1);
    CscTracker<2> tracker(fields.dof_handler);
    const auto gs_at = [&](const double t) {
      return fields.field([t](const Point<2> &x) { return std::min(1., t * (0.01 + 0.1 * x[0])); });
    };
    tracker.initialize(0., gs_at(0.));
    // Steps of 0.25 s: g_s reaches 1 at least 0.5 s after 0.99, so no step
    // that crosses a fraction holds the kink at g_s = 1.
    for (unsigned int k = 1; k <= 480; ++k)
      tracker.update(0.25 * k, gs_at(0.25 * k));
    for (const auto i : fields.owned)
      EXPECT_NEAR(tracker.csc()(i), 0.18, 1e-12);
  }
} // namespace
