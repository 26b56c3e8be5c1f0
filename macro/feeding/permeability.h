#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <algorithm>

namespace hottear::macro
{
  /**
   * Permeability of the mush (m^2) at a point with solid fraction g_s: the
   * interface through which the RVEs' permeability tensors will replace the
   * Kozeny-Carman relation at their points (the same idea as the
   * LawSelector of the mechanics).
   */
  template <int dim> class Permeability
  {
  public:
    virtual ~Permeability() = default;

    /** K(x, g_s), symmetric positive definite (m^2). */
    virtual dealii::SymmetricTensor<2, dim>
    permeability(const dealii::Point<dim> &point, const double solid_fraction) const = 0;
  };

  /**
   * Kozeny-Carman: K = lambda^2 (1 - g_s)^3 / (C g_s^2) times the identity
   * (docs/theory.md, eq. F2), lambda a length (secondary dendrite arm
   * spacing or grain size, Feeding/Permeability length), C =
   * Feeding/Kozeny-Carman constant (180 for packed spheres of diameter
   * lambda). g_s is clamped to [minimum_solid_fraction, 1 - 1e-6] so that K
   * stays finite in the liquid and positive at the root.
   */
  template <int dim> class KozenyCarman : public Permeability<dim>
  {
  public:
    static constexpr double minimum_solid_fraction = 0.01;

    KozenyCarman(const double length, const double constant)
        : length(length), constant(constant)
    {
    }

    /** The scalar K(g_s), m^2. */
    double
    scalar(const double solid_fraction) const
    {
      const double gs = std::min(std::max(solid_fraction, minimum_solid_fraction), 1. - 1e-6);
      const double gl = 1. - gs;
      return length * length * gl * gl * gl / (constant * gs * gs);
    }

    dealii::SymmetricTensor<2, dim>
    permeability(const dealii::Point<dim> &, const double solid_fraction) const override
    {
      return scalar(solid_fraction) * dealii::unit_symmetric_tensor<dim>();
    }

  private:
    double length;
    double constant;
  };
} // namespace hottear::macro
