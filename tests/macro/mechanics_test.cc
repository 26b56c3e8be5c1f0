// Macro mechanics against closed forms (issue 13): patch test, free and
// constrained thermal contraction, Norton creep, the viscosity-tensor law.
// Temperature and g_s are prescribed fields (prescribed_fields.h).
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <macro/mechanics/mechanics_model.h>
#include <macro/mechanics/viscosity_tensor_law.h>

#include <gtest/gtest.h>

#include <cmath>

#include "prescribed_fields.h"

namespace
{
  using namespace hottear::macro;
  using namespace dealii;
  using Fields = test_fields::PrescribedFields<2>;

  /** Elastic solid (no creep), every point coherent. */
  MechanicsParameters
  elastic_parameters()
  {
    MechanicsParameters p;
    p.enabled                     = true;
    p.solid.law.young_modulus_cold = 70e9;
    p.solid.law.young_modulus_hot  = 70e9;
    p.solid.law.poisson_ratio      = 0.3;
    p.solid.law.norton_prefactor   = 0.;
    p.solid.thermal_expansion      = 2.4e-5;
    return p;
  }

  /** Max over owned metal quadrature points of |f(state)|. */
  template <typename F>
  double
  max_over_points(const MechanicsModel<2> &model, const Fields &fields, const F &f)
  {
    double worst = 0.;
    for (const auto &cell : fields.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < model.n_quadrature_points(); ++q)
          worst = std::max(worst, std::abs(f(model.cell_states(cell)[q])));
    return Utilities::MPI::max(worst, MPI_COMM_WORLD);
  }

  /** Affine displacement u = A x + b with a rotation part. */
  class AffineDisplacement : public Function<2>
  {
  public:
    AffineDisplacement() : Function<2>(2) {}
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      return c == 0 ? 1e-4 + 2e-3 * x[0] + 1.5e-3 * x[1] : -2e-4 + 0.5e-3 * x[0] - 1e-3 * x[1];
    }
  };

  TEST(Mechanics, PatchTestReproducesAnAffineFieldOnADistortedMesh)
  {
    const auto warp = [](const Point<2> &x) {
      return Point<2>(x[0] + 0.03 * std::sin(7. * x[1] + 3. * x[0]),
                      x[1] + 0.02 * std::sin(5. * x[0]) * x[1]);
    };
    Fields fields(1., 0.5, 6, 4, MPI_COMM_WORLD, warp);
    MechanicsParameters p = elastic_parameters();
    p.constraints.fixed_ids = { 0, 1, 2, 3 };
    MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
    model.set_boundary_displacement(std::make_shared<AffineDisplacement>());
    model.setup();
    const auto T = fields.constant(600.), gs = fields.constant(1.);
    model.initialize(0., T, gs);
    ASSERT_TRUE(model.step(1., T, gs)) << model.failure_report();

    // Every node (interior ones included) carries the affine field.
    const AffineDisplacement exact;
    const auto &dofs = model.get_dof_handler();
    double worst     = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          for (unsigned int c = 0; c < 2; ++c)
            worst = std::max(worst,
                             std::abs(model.displacement()(cell->vertex_dof_index(v, c, 0)) -
                                      exact.value(cell->vertex(v), c)));
    worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
    EXPECT_LT(worst, 1e-14);

    // Constant stress: plane strain Hooke's law of eps = sym(A).
    const double E = 70e9, nu = 0.3, lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
                 mu = E / (2 * (1 + nu));
    const double exx = 2e-3, eyy = -1e-3, exy = 0.5 * (1.5e-3 + 0.5e-3);
    const double sxx = lambda * (exx + eyy) + 2 * mu * exx, syy = lambda * (exx + eyy) + 2 * mu * eyy,
                 sxy = 2 * mu * exy, szz = lambda * (exx + eyy);
    const double scale = std::abs(sxx);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[0][0] - sxx; }),
              1e-9 * scale);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[1][1] - syy; }),
              1e-9 * scale);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[0][1] - sxy; }),
              1e-9 * scale);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[2][2] - szz; }),
              1e-9 * scale);
  }

  /** In-plane stress magnitude (the 2-D model's balance), Pa. */
  double
  in_plane(const MaterialPointState &s)
  {
    return std::sqrt(s.stress[0][0] * s.stress[0][0] + s.stress[1][1] * s.stress[1][1] +
                     2. * s.stress[0][1] * s.stress[0][1]);
  }

  TEST(Mechanics, FreeBarCooledUniformlyCarriesNoStress)
  {
    // Plane strain: the bar is free in its plane, held along z (eps_zz = 0).
    // In-plane stress is zero; sigma_zz = E alpha |dT| holds the z contraction;
    // the in-plane strain is (1 + nu) alpha dT.
    for (const bool creep : { false, true })
    {
      Fields fields(0.1, 0.01, 20, 4);
      MechanicsParameters p = elastic_parameters();
      if (creep)
      {
        p.solid.law.norton_prefactor  = 3e-25;
        p.solid.law.young_modulus_hot = 20e9;
      }
      p.constraints.symmetry_ids = { 0, 2 };
      MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
      model.setup();
      const auto gs = fields.constant(1.);
      model.initialize(0., fields.constant(800.), gs);
      for (unsigned int k = 1; k <= 4; ++k)
        ASSERT_TRUE(model.step(k, fields.constant(800. - 25. * k), gs)) << model.failure_report();
      const double scale = 70e9 * 2.4e-5 * 100.;
      EXPECT_LT(max_over_points(model, fields, in_plane), 1e-9 * scale) << "creep " << creep;
      if (creep)
        continue;
      EXPECT_LT(max_over_points(model, fields,
                                [&](const auto &s) { return s.stress[2][2] - scale; }),
                1e-9 * scale);
      double worst = 0.;
      for (const auto &cell : model.get_dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
            worst = std::max(worst,
                             std::abs(model.displacement()(cell->vertex_dof_index(v, 0, 0)) -
                                      1.3 * 2.4e-5 * (-100.) * cell->vertex(v)[0]));
      EXPECT_LT(Utilities::MPI::max(worst, MPI_COMM_WORLD), 1e-15);
    }
  }

  TEST(Mechanics, ConstrainedBarGivesThePlaneStrainThermalStress)
  {
    Fields fields(0.1, 0.01, 20, 4);
    MechanicsParameters p      = elastic_parameters();
    p.constraints.symmetry_ids = { 0, 1, 2 }; // both ends held along x, bottom along y
    MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
    model.setup();
    const auto gs = fields.constant(1.);
    model.initialize(0., fields.constant(800.), gs);
    ASSERT_TRUE(model.step(1., fields.constant(700.), gs)) << model.failure_report();
    // eps_xx = eps_zz = 0, sigma_yy = 0: sigma_xx = sigma_zz = -E alpha dT / (1 - nu).
    const double expected = 70e9 * 2.4e-5 * 100. / (1. - 0.3);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[0][0] - expected; }),
              1e-9 * expected);
    EXPECT_LT(max_over_points(model, fields, [&](const auto &s) { return s.stress[2][2] - expected; }),
              1e-9 * expected);
    EXPECT_LT(max_over_points(model, fields, [](const auto &s) { return s.stress[1][1]; }),
              1e-9 * expected);
    EXPECT_GT(expected, 0.) << "cooling a held bar puts it in tension";
  }

  TEST(Mechanics, ViscousBarUnderConstantLoadCreepsAtTheNortonRate)
  {
    Fields fields(0.1, 0.01, 10, 2);
    MechanicsParameters p          = elastic_parameters();
    const double A = 1e-22, n = 3., load = 5e6;
    p.solid.law.norton_prefactor   = A;
    p.solid.law.activation_energy  = 0.;
    p.solid.law.norton_exponent    = n;
    p.constraints.symmetry_ids     = { 0, 2 };
    p.constraints.traction_ids     = { 1 };
    p.constraints.traction         = { load, 0. };
    MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
    model.setup();
    const auto T = fields.constant(800.), gs = fields.constant(1.);
    model.initialize(0., T, gs);
    for (unsigned int k = 1; k <= 40; ++k)
      ASSERT_TRUE(model.step(0.05 * k, T, gs)) << model.failure_report();
    // Steady plane-strain creep: s_zz = 0, sigma_eq = sqrt(3)/2 load,
    // d_xx = 3/2 A sigma_eq^(n-1) s_xx with s_xx = load / 2.
    const double sigma_eq = std::sqrt(3.) / 2. * load;
    const double expected = 1.5 * A * std::pow(sigma_eq, n - 1.) * 0.5 * load;
    EXPECT_LT(max_over_points(model, fields,
                              [&](const auto &s) { return s.strain_rate[0][0] - expected; }),
              1e-6 * expected);
    EXPECT_LT(max_over_points(model, fields,
                              [&](const auto &s) { return s.strain_rate[1][1] + expected; }),
              1e-6 * expected);
    // The creep strain of one step dwarfs the elastic strain: the rate is creep's.
    EXPECT_GT(expected * 0.05, 4. * load / 70e9);
  }

  TEST(Mechanics, ConstantViscosityTensorMatchesTheLinearViscousLaw)
  {
    const double eta = 2e3, zeta = 5e3;
    const auto run = [&](const bool tensor) {
      Fields fields(0.1, 0.02, 8, 4);
      MechanicsParameters p             = elastic_parameters();
      p.mush.liquid_shear_viscosity     = eta;
      p.mush.liquid_bulk_viscosity      = zeta;
      p.constraints.fixed_ids           = { 0 };
      p.constraints.traction_ids        = { 1, 3 };
      p.constraints.traction            = { 30., -12. };
      MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
      Tensor<2, 3> V;
      V[0][0] = V[1][1] = zeta + 4. * eta / 3.;
      V[0][1] = V[1][0] = zeta - 2. * eta / 3.;
      V[2][2]           = eta;
      const ViscosityTensorLaw law(V);
      if (tensor)
        model.set_law_selector(
            [&](const Point<2> &, double, double, bool) -> const ConstitutiveLaw * { return &law; });
      model.setup();
      const auto T = fields.constant(950.), gs = fields.constant(0.2); // non-coherent mush
      model.initialize(0., T, gs);
      for (unsigned int k = 1; k <= 3; ++k)
        EXPECT_TRUE(model.step(0.5 * k, T, gs)) << model.failure_report();
      Vector<double> u(model.displacement().size());
      for (const auto i : model.displacement().locally_owned_elements())
        u(i) = model.displacement()(i);
      Utilities::MPI::sum(u, MPI_COMM_WORLD, u);
      return u;
    };
    const Vector<double> reference = run(false), with_tensor = run(true);
    ASSERT_GT(reference.linfty_norm(), 0.);
    Vector<double> difference = reference;
    difference -= with_tensor;
    EXPECT_LT(difference.linfty_norm(), 1e-12 * reference.linfty_norm());
  }

  TEST(Mechanics, ConsistentTangentGivesQuadraticNewtonConvergence)
  {
    // A hot creeping bar pulled hard: Newton must converge in few iterations.
    Fields fields(0.1, 0.01, 10, 2);
    MechanicsParameters p         = elastic_parameters();
    p.solid.law.norton_prefactor  = 1e-36; // creep rate ~ 1e-2 /s at 8 MPa
    p.solid.law.activation_energy = 0.;
    p.solid.law.norton_exponent   = 5.;
    p.constraints.symmetry_ids    = { 0, 2 };
    p.constraints.traction_ids    = { 1 };
    p.constraints.traction        = { 8e6, 0. };
    MechanicsModel<2> model(p, fields.triangulation, fields.dof_handler);
    model.setup();
    const auto T = fields.constant(800.), gs = fields.constant(1.);
    model.initialize(0., T, gs);
    for (unsigned int k = 1; k <= 5; ++k)
    {
      ASSERT_TRUE(model.step(0.2 * k, T, gs)) << model.failure_report();
      // Quadratic: once in the basin, each residual is below the square of
      // the previous one relative to the first (r_{k+1}/r_0 <= 10 (r_k/r_0)^2).
      const auto &r = model.statistics().last_residuals;
      ASSERT_GE(r.size(), 3u);
      EXPECT_LE(r.size(), 8u) << "step " << k;
      for (unsigned int i = r.size() - 2; i + 1 < r.size(); ++i)
        EXPECT_LE(r[i + 1] / r[0], 10. * std::pow(r[i] / r[0], 2)) << "step " << k << " it " << i;
    }
  }
} // namespace
