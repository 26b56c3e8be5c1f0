// Defects of the thermal model measured by the issue 11 review, one test
// each: the lever path's solidus, crossing times within the ARKode step,
// the minimum step, and the messages (Gmsh tags, the tolerance hint).
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/tria.h>

#include <macro/base/exceptions.h>
#include <macro/material/solidification_path.h>
#include <macro/thermal/thermal_model.h>
#include <macro/verification/neumann_solution.h>

#include <gtest/gtest.h>

#include "step_compare.h"
#include "test_scenes.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace
{
  using namespace hottear::macro;

  ThermalParameters
  al_1cu_lever_slab()
  {
    ThermalParameters p              = test_scenes::neumann_slab(100, 10.);
    p.material.solidification_path   = "lever";
    p.material.liquidus_temperature  = 930.1;
    p.material.solidus_temperature   = 821.;
    p.material.melting_temperature   = 933.5;
    p.material.partition_coefficient = 0.17;
    return p;
  }

  // Defect 2: the lever rule is solid at (T_l - (1 - k) T_m) / k = 913.5 K
  // for Al-1Cu, not at the eutectic 821 K (Material/Solidus temperature).
  TEST(Defects, LeverPathSolidusIsWhereTheSolidFractionReachesOne)
  {
    const auto lever = make_solidification_path("lever", 930.1, 821., 933.5, 0.17, 0.5);
    EXPECT_NEAR(lever->solidus(), (930.1 - 0.83 * 933.5) / 0.17, 1e-9);
    EXPECT_NEAR(lever->solidus(), 913.5, 1e-9);
    EXPECT_EQ(lever->solid_fraction(lever->solidus()), 1.);
    EXPECT_LT(lever->solid_fraction(lever->solidus() + 0.01), 1.);
    // Scheil keeps liquid down to the eutectic.
    const auto scheil = make_solidification_path("scheil", 930.1, 821., 933.5, 0.17, 0.5);
    EXPECT_EQ(scheil->solidus(), 821.);

    // Solidus times on a slab: every node colder than 913.5 K has one, and
    // every node that has one is solid.
    const ThermalParameters p = al_1cu_lever_slab();
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    model.run();
    unsigned int n_solid = 0;
    for (const auto i : model.temperature().locally_owned_elements())
    {
      const double t_s = model.solidification_time(false)(i);
      if (model.temperature()(i) < 913.5 - 1e-6)
      {
        EXPECT_GE(t_s, 0.) << "node " << i << " at " << model.temperature()(i) << " K";
        ++n_solid;
      }
      if (t_s >= 0.)
        EXPECT_EQ(model.solid_fraction()(i), 1.) << "node " << i;
    }
    EXPECT_GT(n_solid, 5u);
  }

  // Defect 3: crossing times are interpolated within the accepted ARKode
  // step, not between output steps: with output every 5 s the liquidus time
  // of every node of the Neumann slab lies where its T, sampled every 0.01 s,
  // passes the liquidus, and it is the same bits as with output every 0.5 s.
  TEST(Defects, LiquidusTimesFollowTheNeumannFrontWhateverTheOutputInterval)
  {
    ThermalParameters coarse    = test_scenes::neumann_slab(100, 10.);
    coarse.time.output_interval = 5.;
    ThermalParameters fine      = coarse;
    fine.time.output_interval   = 0.5;
    ThermalModel<2> a(coarse, MPI_COMM_SELF), b(fine, MPI_COMM_SELF);
    a.setup();
    b.setup();
    a.run();
    b.run();
    EXPECT_EQ(test_scenes::n_bitwise_differences(a.solidification_time(true),
                                                 b.solidification_time(true)),
              0u);

    // The time each node's T passes the liquidus, sampled every 0.01 s by
    // ARKode's dense output (observers only: the same integration).
    ThermalParameters sampled    = coarse;
    sampled.time.output_interval = 0.01;
    ThermalModel<2> c(sampled, MPI_COMM_SELF);
    c.setup();
    const double liquidus = c.solidification_path().liquidus();
    std::vector<double> first_below(c.temperature().locally_owned_size(), -1.);
    c.add_observer(
        [&](const ThermalModel<2> &m)
        {
          for (unsigned int k = 0; k < first_below.size(); ++k)
            if (first_below[k] < 0. && m.temperature().begin()[k] <= liquidus)
              first_below[k] = m.time();
        });
    c.run();
    EXPECT_EQ(test_scenes::n_bitwise_differences(a.solidification_time(true),
                                                 c.solidification_time(true)),
              0u);
    double worst   = 0.;
    unsigned int n = 0;
    for (unsigned int k = 0; k < first_below.size(); ++k)
    {
      const double t_l = a.solidification_time(true).begin()[k];
      if (first_below[k] <= 0.)
        continue; // fixed wall nodes (0) and nodes the front has not reached
      // The crossing lies in the last sampling interval before first_below.
      worst = std::max(worst,
                       std::max(t_l - first_below[k], first_below[k] - 0.01 - t_l));
      ++n;
    }
    std::cout << "liquidus time outside its 0.01 s sampling interval by at most " << worst
              << " s over " << n << " nodes" << std::endl;
    EXPECT_GT(n, 20u);
    // Linear interpolation in T within the accepted step against the dense
    // output: a few hundredths of a second (between output steps 5 s apart
    // it would be seconds).
    EXPECT_LT(worst, 0.1);
  }

  // Defect 4: ARKStepSetMinStep is set. A minimum step the stiff start
  // cannot pass ends the run with ARKode's error and the hint names it.
  TEST(Defects, MinimumStepIsEnforced)
  {
    ThermalParameters p   = test_scenes::neumann_slab(100, 10.);
    p.time.minimum_step   = 2.;
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    try
    {
      model.run();
      FAIL() << "a run whose steps must be below Time/Minimum step = 2 s succeeded";
    }
    catch (const SolverError &error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find("time integration stopped at t = "), std::string::npos) << message;
      EXPECT_NE(message.find("hmin"), std::string::npos) << message;
      EXPECT_NE(message.find("lower Time/Minimum step"), std::string::npos) << message;
    }
  }

  // Defect 7: the tolerance hint only where tolerances or steps can help.
  TEST(Defects, HintOnlyForStepFailures)
  {
    ThermalParameters p = test_scenes::neumann_slab(50, 1.);
    ThermalModel<2> failing_source(p, MPI_COMM_SELF);
    struct ThrowingSource : dealii::Function<2>
    {
      double
      value(const dealii::Point<2> &, const unsigned int) const override
      {
        if (get_time() > 0.5)
          throw std::runtime_error("source table ends at 0.5 s");
        return 0.;
      }
    };
    failing_source.set_heat_source(std::make_shared<ThrowingSource>());
    failing_source.setup();
    try
    {
      failing_source.run();
      FAIL() << "the failing source was not reported";
    }
    catch (const SolverError &error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find("error in the right-hand side: source table ends at 0.5 s"),
                std::string::npos)
          << message;
      EXPECT_EQ(message.find("hint:"), std::string::npos) << message;
    }
    p.time.maximum_steps = 5;
    ThermalModel<2> too_few(p, MPI_COMM_SELF);
    too_few.setup();
    try
    {
      too_few.run();
      FAIL() << "5 steps were enough";
    }
    catch (const SolverError &error)
    {
      EXPECT_NE(std::string(error.what()).find("hint: raise Time/Maximum steps"),
                std::string::npos)
          << error.what();
    }
  }

  // Defect 7: a mesh tagged as the old help said (0 = metal, 1 = mould) is
  // refused instead of silently turning the mould into metal.
  TEST(Defects, GmshTagsZeroAndOneAreRefusedAsAmbiguous)
  {
    dealii::Triangulation<2> tria;
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, { 10, 1 }, { 0., 0. }, { 0.1, 0.01 },
                                                      true);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(cell->center()[0] < 0.05 ? 0 : 1);
    const std::string name = "ambiguous_tags.msh";
    {
      std::ofstream out(name);
      dealii::GridOut grid_out;
      grid_out.set_flags(dealii::GridOutFlags::Msh(true, false));
      grid_out.write_msh(tria, out);
    }
    ThermalParameters p  = test_scenes::neumann_slab(10);
    p.geometry.type      = "gmsh";
    p.geometry.mesh_file = name;
    ThermalModel<2> model(p, MPI_COMM_SELF);
    try
    {
      model.setup();
      FAIL() << "tags 0 and 1 accepted";
    }
    catch (const InputError &error)
    {
      EXPECT_NE(std::string(error.what())
                    .find("Geometry/Mesh file = ambiguous_tags.msh: cells have physical tags 0 "
                          "and 1, which is ambiguous"),
                std::string::npos)
          << error.what();
    }
  }
} // namespace
