#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <macro/feeding/permeability.h>
#include <macro/mechanics/viscosity_tensor_law.h>

#include <micro/rve/micro_model.h>

#include <coupling/casting/coupling_parameters.h>

#include <array>
#include <iosfwd>
#include <vector>

namespace hottear::coupling
{
  /** What one point's RVE hands the macro model in two-way coupling. */
  struct Exchange
  {
    bool valid = false;
    std::array<double, 3> location{ { 0., 0., 0. } };
    /** The RVE's tangent d sigma' / d[D_xx, D_yy, 2 D_xy] (Pa s). */
    std::array<std::array<double, 3>, 3> tangent{};
    /** K_rve / K_KC(g_s of the RVE): xx, yy, xy. */
    std::array<double, 3> permeability_ratio{ { 1., 1., 0. } };
  };

  /**
   * Two-way FE2: the RVEs' responses in place of the macro mushy-zone law
   * and of Kozeny-Carman "around" their points (docs/coupling.md, "Two-way"):
   * a quadrature point takes the response of its nearest RVE point when
   * that is closer than Coupling/Influence radius and its own g_s is in the
   * Coupling window (piecewise constant over the Voronoi cells of the
   * points, cut at the radius). The viscosity is the RVE's tangent as it is
   * (a ViscosityTensorLaw); the permeability is Kozeny-Carman at the
   * quadrature point's g_s times the RVE's ratio K_rve / K_KC(g_s,rve), so
   * the RVE's correction is carried, not its g_s. Elsewhere the built-in
   * laws.
   */
  template <int dim> class CoupledLaws : public macro::Permeability<dim>
  {
  public:
    CoupledLaws(const CouplingParameters &parameters,
                const double permeability_length,
                const double kozeny_carman_constant);

    /** Replaces the exchanged responses (one per point; invalid ones are skipped). */
    void
    set(const std::vector<Exchange> &exchanges);

    const std::vector<Exchange> &
    get() const
    {
      return current;
    }

    /** The largest relative change from the current exchange to @p next (0 if none is valid). */
    double
    change(const std::vector<Exchange> &next) const;

    /** The law at a quadrature point (LawSelector), nullptr for the built-in one. */
    const macro::ConstitutiveLaw *
    law(const dealii::Point<dim> &point, const double solid_fraction) const;

    dealii::SymmetricTensor<2, dim>
    permeability(const dealii::Point<dim> &point, const double solid_fraction) const override;

    /** Quadrature-point evaluations that took an RVE's law / permeability so far. */
    unsigned long n_law_uses = 0, n_permeability_uses = 0;

    void
    save(std::ostream &out) const;
    void
    load(std::istream &in);

  private:
    /** The nearest valid point within the radius, or -1. */
    int
    nearest(const dealii::Point<dim> &point, const double solid_fraction) const;

    CouplingParameters parameters;
    macro::KozenyCarman<dim> kozeny_carman;
    std::vector<Exchange> current;
    std::vector<macro::ViscosityTensorLaw> laws;
  };

  /** The exchange of one RVE output at @p location, with Kozeny-Carman for the ratio. */
  Exchange
  make_exchange(const std::array<double, 3> &location,
                const micro::MacroOutput &output,
                const double permeability_length,
                const double kozeny_carman_constant);
} // namespace hottear::coupling
