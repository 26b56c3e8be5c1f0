// Verification by a manufactured solution without phase change
// (docs/macro.md, "Verification"): spatial orders (L2 2, H1 1) on a mesh
// sequence with tight tolerances, and temporal orders of ARKode's DIRK
// methods with fixed steps against a tight adaptive reference.
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <macro/thermal/thermal_model.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace hottear::macro;
  using namespace dealii;

  constexpr double side      = 0.1;             // m
  constexpr double rho_c     = 2.7e6;           // J/m^3/K
  constexpr double k         = 100.;            // W/m/K
  constexpr double base      = 600.;            // K
  constexpr double amplitude = 50.;             // K
  constexpr double omega     = 2. * M_PI / 10.; // 1/s

  /** T = T0 + dT cos(pi x/L) cos(pi y/L) sin(omega t): insulated sides, uniform T at t = 0. */
  class ExactTemperature : public Function<2>
  {
  public:
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      return base + amplitude * shape(p) * std::sin(omega * get_time());
    }
    Tensor<1, 2>
    gradient(const Point<2> &p, const unsigned int = 0) const override
    {
      const double a = M_PI / side, s = amplitude * std::sin(omega * get_time());
      Tensor<1, 2> g;
      g[0] = -s * a * std::sin(a * p[0]) * std::cos(a * p[1]);
      g[1] = -s * a * std::cos(a * p[0]) * std::sin(a * p[1]);
      return g;
    }
    static double
    shape(const Point<2> &p)
    {
      return std::cos(M_PI * p[0] / side) * std::cos(M_PI * p[1] / side);
    }
  };

  /** f = rho c dT/dt - k lap T. */
  class Source : public Function<2>
  {
  public:
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      const double t = get_time(), a = M_PI / side;
      return amplitude * ExactTemperature::shape(p) *
             (rho_c * omega * std::cos(omega * t) + k * 2. * a * a * std::sin(omega * t));
    }
  };

  ThermalParameters
  mms_parameters(const unsigned int refinement, const double rtol)
  {
    ThermalParameters p;
    p.geometry.type                 = "slab";
    p.geometry.length               = side;
    p.geometry.width                = side;
    p.geometry.cells_along_length   = 4;
    p.geometry.global_refinement    = refinement;
    p.material.density              = 2700.;
    p.material.specific_heat        = 1000.;
    p.material.thermal_conductivity = k;
    p.material.latent_heat          = 0.;
    p.initial.temperature           = base;
    p.boundary.left_type            = "insulated";
    p.time.end_time                 = 4.;
    p.time.output_interval          = 4.;
    p.time.relative_tolerance       = rtol;
    p.time.absolute_tolerance       = rtol * base;
    p.output.write_fields           = false;
    return p;
  }

  struct Errors
  {
    double l2, h1;
    Vector<double> nodal;
  };

  Errors
  run(const ThermalParameters &p)
  {
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.set_heat_source(std::make_shared<Source>());
    model.setup();
    model.run();
    ExactTemperature exact;
    exact.set_time(model.time());
    Vector<double> cellwise(model.get_triangulation().n_active_cells());
    Vector<double> solution(model.temperature());
    VectorTools::integrate_difference(
        model.get_dof_handler(), solution, exact, cellwise, QGauss<2>(3), VectorTools::L2_norm);
    const double l2 = VectorTools::compute_global_error(
        model.get_triangulation(), cellwise, VectorTools::L2_norm);
    VectorTools::integrate_difference(
        model.get_dof_handler(), solution, exact, cellwise, QGauss<2>(3), VectorTools::H1_seminorm);
    const double h1 = VectorTools::compute_global_error(
        model.get_triangulation(), cellwise, VectorTools::H1_seminorm);
    return { l2, h1, solution };
  }

  TEST(ManufacturedSolution, SpatialOrdersAreTwoInL2AndOneInH1)
  {
    std::vector<Errors> errors;
    for (unsigned int r = 1; r <= 4; ++r)
      errors.push_back(run(mms_parameters(r, 1e-9)));
    for (unsigned int i = 1; i < errors.size(); ++i)
    {
      const double l2_order = std::log2(errors[i - 1].l2 / errors[i].l2);
      const double h1_order = std::log2(errors[i - 1].h1 / errors[i].h1);
      std::cout << "cells " << (8 << i) << "^2: L2 " << errors[i].l2 << " (order " << l2_order
                << "), H1 " << errors[i].h1 << " (order " << h1_order << ")" << std::endl;
      EXPECT_NEAR(l2_order, 2., 0.15);
      EXPECT_NEAR(h1_order, 1., 0.15);
    }
  }

  void
  check_temporal_order(const unsigned int method_order)
  {
    const Errors reference = run(mms_parameters(1, 1e-12));
    std::vector<double> errors;
    for (const double dt : { 0.4, 0.2, 0.1, 0.05 })
    {
      ThermalParameters p = mms_parameters(1, 1e-6);
      p.time.fixed_step   = dt;
      p.time.method_order = method_order;
      Errors e            = run(p);
      e.nodal -= reference.nodal;
      errors.push_back(e.nodal.linfty_norm());
    }
    for (unsigned int i = 1; i < errors.size(); ++i)
    {
      const double order = std::log2(errors[i - 1] / errors[i]);
      std::cout << "method order " << method_order << ", dt " << 0.4 / (1 << i) << ": max error "
                << errors[i] << " K (order " << order << ")" << std::endl;
      EXPECT_NEAR(order, double(method_order), 0.3);
    }
  }

  TEST(ManufacturedSolution, TemporalOrderOfSecondOrderDirkIsTwo)
  {
    check_temporal_order(2);
  }

  TEST(ManufacturedSolution, TemporalOrderOfThirdOrderDirkIsThree)
  {
    check_temporal_order(3);
  }
} // namespace
