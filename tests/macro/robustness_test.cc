// Stiff and extreme cases (they end cleanly, or fail with a message giving
// the time, step size and SUNDIALS counters), Gmsh import, and bad input
// (a message naming the entry).
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/tria.h>

#include <macro/base/exceptions.h>
#include <macro/thermal/thermal_model.h>
#include <macro/verification/neumann_solution.h>

#include <gtest/gtest.h>

#include <fstream>

#include "test_scenes.h"

namespace
{
  using namespace hottear::macro;

  struct Outcome
  {
    double worst_front_error = 0.;
    double min_temperature = 1e300, max_temperature = -1e300;
    double min_solid = 1e300, max_solid = -1e300;
    double final_solid_volume = 0.;
    double worst_imbalance = 0., largest_heat = 0.;
    unsigned int n_outputs = 0;
    SolverStatistics statistics;
  };

  Outcome
  run(const ThermalParameters &p, const bool neumann)
  {
    const auto &m = p.material;
    const verification::NeumannSolution exact(m.density,
                                              m.specific_heat,
                                              m.thermal_conductivity,
                                              m.latent_heat,
                                              0.5 *
                                                  (m.liquidus_temperature + m.solidus_temperature),
                                              p.boundary.left_temperature,
                                              p.initial.temperature);
    const double cell = p.geometry.length / p.geometry.cells_along_length;
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    Outcome o;
    double initial = 0.;
    model.add_observer(
        [&](const ThermalModel<2> &mm)
        {
          if (mm.time() == 0.)
            initial = mm.total_enthalpy();
          o.min_temperature    = std::min(o.min_temperature, mm.temperature().min());
          o.max_temperature    = std::max(o.max_temperature, mm.temperature().max());
          o.min_solid          = std::min(o.min_solid, mm.solid_fraction().min());
          o.max_solid          = std::max(o.max_solid, mm.solid_fraction().max());
          o.final_solid_volume = mm.solid_volume();
          o.largest_heat       = std::max(o.largest_heat, std::abs(mm.heat_received()));
          o.worst_imbalance    = std::max(
              o.worst_imbalance, std::abs(mm.total_enthalpy() - initial - mm.heat_received()));
          const double x = exact.front_position(mm.time());
          if (neumann && x > 5. * cell)
            o.worst_front_error =
                std::max(o.worst_front_error, std::abs(mm.front_position() - x) / x);
          ++o.n_outputs;
        });
    model.run();
    o.statistics = model.statistics();
    std::cout << "front error " << o.worst_front_error << ", T in [" << o.min_temperature << ", "
              << o.max_temperature << "] K, " << o.statistics.summary() << std::endl;
    return o;
  }

  void
  expect_bounded(const Outcome &o, const double low, const double high)
  {
    EXPECT_GE(o.min_solid, 0.);
    EXPECT_LE(o.max_solid, 1.);
    // DIRK methods are not positivity-preserving: allow over/undershoots of
    // the order of the absolute tolerance (1e-3 K).
    EXPECT_GE(o.min_temperature, low - 1e-2);
    EXPECT_LE(o.max_temperature, high + 1e-2);
    EXPECT_LT(o.worst_imbalance, 1e-9 * o.largest_heat);
  }

  TEST(Stiff, FreezingRangeOfHundredthKelvin)
  {
    ThermalParameters p             = test_scenes::neumann_slab(100, 10.);
    p.material.liquidus_temperature = 900.005;
    p.material.solidus_temperature  = 899.995;
    const Outcome o                 = run(p, true);
    expect_bounded(o, 300., 950.);
    EXPECT_EQ(o.n_outputs, 11u);
    EXPECT_LT(o.worst_front_error, 0.02);
  }

  TEST(Stiff, TenTimesTheLatentHeat)
  {
    ThermalParameters p = test_scenes::neumann_slab(100, 10.);
    p.material.latent_heat *= 10.;
    const Outcome o = run(p, true);
    expect_bounded(o, 300., 950.);
    EXPECT_LT(o.worst_front_error, 0.02);
  }

  TEST(Stiff, HeatTransferCoefficientOfTenToTheFive)
  {
    ThermalParameters p                  = test_scenes::neumann_slab(100, 10.);
    p.boundary.left_type                 = "heat transfer";
    p.boundary.heat_transfer_coefficient = 1e5;
    p.boundary.ambient_temperature       = 300.;
    const Outcome o                      = run(p, false);
    // Maximum principle: lumped mass and an M-matrix keep T within the data.
    expect_bounded(o, 300., 950.);
    EXPECT_GT(o.final_solid_volume, 0.);
  }

  TEST(Stiff, VeryLongEndTimeSolidifiesTheWholeCasting)
  {
    ThermalParameters p = test_scenes::casting(2, 2e5);
    const Outcome o     = run(p, false);
    expect_bounded(o, 300., 950.);
    // Everything solid and close to ambient after 2e5 s (about 55 h).
    EXPECT_DOUBLE_EQ(o.min_solid, 0.);
    const double bar_and_feeder = 0.1 * 0.01 + 0.02 * 0.02;
    EXPECT_NEAR(o.final_solid_volume, bar_and_feeder, 1e-9);
    EXPECT_LT(o.statistics.n_steps, 5000);
  }

  TEST(Stiff, TooFewStepsFailsWithTimeStepAndCounters)
  {
    ThermalParameters p  = test_scenes::neumann_slab(100, 10.);
    p.time.maximum_steps = 5;
    try
    {
      run(p, false);
      FAIL() << "expected a SolverError";
    }
    catch (const SolverError &error)
    {
      const std::string message = error.what();
      std::cout << message << std::endl;
      EXPECT_NE(message.find("time integration stopped at t = "), std::string::npos);
      EXPECT_NE(message.find("last step dt = "), std::string::npos);
      EXPECT_NE(message.find("steps="), std::string::npos);
      EXPECT_NE(message.find("mxstep"), std::string::npos);
    }
  }

  // ---------------------------------------------------------------- Gmsh

  /** Writes the Neumann slab's mesh as a Gmsh file (boundary 0 untagged). */
  std::string
  write_slab_msh(const ThermalParameters &p)
  {
    dealii::Triangulation<2> tria;
    dealii::GridGenerator::subdivided_hyper_rectangle(tria,
                                                      { p.geometry.cells_along_length, 1 },
                                                      { 0., 0. },
                                                      { p.geometry.length, p.geometry.width },
                                                      true);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(1); // Gmsh tag 1 = metal
    const std::string name = "slab_test.msh";
    std::ofstream out(name);
    dealii::GridOut grid_out;
    grid_out.set_flags(dealii::GridOutFlags::Msh(true, false));
    grid_out.write_msh(tria, out);
    return name;
  }

  TEST(Gmsh, ImportedSlabGivesTheSameFrontAsTheBuiltInSlab)
  {
    const ThermalParameters slab = test_scenes::neumann_slab(50, 5.);
    ThermalParameters gmsh       = slab;
    gmsh.geometry.type           = "gmsh";
    gmsh.geometry.mesh_file      = write_slab_msh(slab);
    // Boundary id 0 is the left side in both meshes; for gmsh it is a fixed-T id.
    gmsh.boundary.left_type             = "insulated";
    gmsh.boundary.fixed_temperature_ids = { 0 };
    gmsh.boundary.fixed_temperature     = slab.boundary.left_temperature;
    double front[2]                     = { 0., 0. };
    for (unsigned int i = 0; i < 2; ++i)
    {
      ThermalModel<2> model(i == 0 ? slab : gmsh, MPI_COMM_SELF);
      model.setup();
      model.run();
      front[i] = model.front_position();
    }
    EXPECT_GT(front[0], 0.01);
    EXPECT_NEAR(front[0], front[1], 1e-9);
  }

  // ---------------------------------------------------------- bad input

  void
  expect_input_error(const ThermalParameters &p, const std::string &expected)
  {
    try
    {
      ThermalModel<2> model(p, MPI_COMM_SELF);
      model.setup();
      FAIL() << "expected an InputError containing \"" << expected << "\"";
    }
    catch (const InputError &error)
    {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos)
          << "message: " << error.what();
    }
  }

  TEST(BadInput, NonPositiveDensity)
  {
    ThermalParameters p = test_scenes::neumann_slab();
    p.material.density  = -1.;
    expect_input_error(p, "Material/Density = -1: it must be positive");
  }

  TEST(BadInput, NonPositiveConductivity)
  {
    ThermalParameters p             = test_scenes::neumann_slab();
    p.material.thermal_conductivity = 0.;
    expect_input_error(p, "Material/Thermal conductivity = 0: it must be positive");
  }

  TEST(BadInput, NonPositiveSpecificHeat)
  {
    ThermalParameters p      = test_scenes::neumann_slab();
    p.material.specific_heat = -900.;
    expect_input_error(p, "Material/Specific heat = -900: it must be positive");
  }

  TEST(BadInput, NonPositiveMouldConductivity)
  {
    ThermalParameters p          = test_scenes::casting();
    p.mould.thermal_conductivity = 0.;
    expect_input_error(p, "Mould/Thermal conductivity = 0: it must be positive");
  }

  TEST(BadInput, SolidusAboveLiquidus)
  {
    ThermalParameters p             = test_scenes::neumann_slab();
    p.material.solidus_temperature  = 910.;
    p.material.liquidus_temperature = 900.;
    expect_input_error(
        p, "Material/Solidus temperature = 910 is not below Material/Liquidus temperature = 900");
  }

  TEST(BadInput, MicroPathNeedsTheTableFromCoupling)
  {
    ThermalParameters p            = test_scenes::neumann_slab();
    p.material.solidification_path = "micro";
    expect_input_error(p,
                       "Material/Solidification path = micro: the path is computed by micro's "
                       "RVE solidification, which macro/ cannot call");
  }

  TEST(BadInput, ScheilNeedsMeltingTemperatureAboveLiquidus)
  {
    ThermalParameters p            = test_scenes::casting();
    p.material.solidification_path = "scheil";
    p.material.melting_temperature = 900.;
    expect_input_error(p, "Material/Melting temperature = 900");
  }

  TEST(BadInput, MissingMeshFile)
  {
    ThermalParameters p  = test_scenes::neumann_slab();
    p.geometry.type      = "gmsh";
    p.geometry.mesh_file = "no_such_mesh.msh";
    p.boundary.left_type = "insulated";
    expect_input_error(p, "Geometry/Mesh file = no_such_mesh.msh: cannot open the file");
  }

  TEST(BadInput, GmshFileWithoutTheNamedBoundaryId)
  {
    ThermalParameters p          = test_scenes::neumann_slab(50);
    p.geometry.type              = "gmsh";
    p.geometry.mesh_file         = write_slab_msh(p);
    p.boundary.left_type         = "insulated";
    p.boundary.heat_transfer_ids = { 7 };
    expect_input_error(p,
                       "Boundary conditions/Heat transfer boundary ids contains 7: the mesh in "
                       "Geometry/Mesh file = slab_test.msh has no boundary with id 7");
  }

  TEST(BadInput, ProbePointOutsideTheDomain)
  {
    ThermalParameters p   = test_scenes::neumann_slab();
    p.output.probe_points = { { 0.5, 0.0005 } };
    expect_input_error(p, "Output/Probe points: the point (0.5 0.0005) is outside the domain");
  }

  TEST(BadInput, SameBoundaryInTwoConditions)
  {
    ThermalParameters p              = test_scenes::casting();
    p.boundary.fixed_temperature_ids = { 0 };
    p.boundary.heat_transfer_ids     = { 0 };
    expect_input_error(p, "both contain id 0");
  }
} // namespace

namespace
{
  /** The Krylov path (CG + AMG) gives the front of the direct solver. */
  TEST(LinearSolver, CgAmgMatchesDirect)
  {
    double front[2];
    for (unsigned int i = 0; i < 2; ++i)
    {
      ThermalParameters p       = hottear::macro::test_scenes::neumann_slab(100, 5.);
      p.linear_solver.type      = i == 0 ? "direct" : "cg-amg";
      p.linear_solver.reduction = 1e-10;
      ThermalModel<2> model(p, MPI_COMM_SELF);
      model.setup();
      EXPECT_EQ(model.linear_solver_name(), p.linear_solver.type);
      model.run();
      front[i] = model.front_position();
      if (i == 1)
      {
        EXPECT_GT(model.statistics().n_linear_iterations, 0);
        std::cout << "cg-amg: " << model.statistics().summary() << std::endl;
      }
    }
    // Same to within the time tolerance (the inexact CG solves change the adaptive steps).
    EXPECT_NEAR(front[1], front[0], 1e-4 * front[0]);
  }
} // namespace
