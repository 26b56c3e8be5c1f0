#pragma once

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>

#include <macro/mechanics/staggered_casting.h>

#include <array>
#include <vector>

namespace hottear::coupling
{
  /** What the macro model gives one point at the end of a step (SI units). */
  struct PointValues
  {
    double temperature    = 0.;
    double solid_fraction = 0.;
    /** D_xx, D_yy, D_xy (tensor component), 1/s: sym grad of the mechanics' velocity. */
    std::array<double, 3> strain_rate{ { 0., 0., 0. } };
    /** Darcy liquid pressure, or Feeding/Ambient pressure without feeding (Pa). */
    double liquid_pressure = 0.;
    /** Cell mean of the brittle-range strain (Criteria) and nodal-interpolated CSC (-1 = undefined). */
    double brittle_strain = 0.;
    double csc            = -1.;
  };

  /**
   * Evaluates the macro fields at fixed points of the metal (the coupled
   * points, and the cell centres the automatic selection watches): each
   * point is located once on the rank that owns its cell, evaluated there
   * with the element's shape functions, and summed to every rank.
   * References @p casting (must outlive it). 2-D only.
   */
  template <int dim> class PointFields
  {
  public:
    PointFields(const macro::StaggeredCasting<dim> &casting, const double ambient_pressure);

    /**
     * Adds @p location; returns false (on every rank) if no metal cell holds
     * it. Collective.
     */
    bool
    add(const std::array<double, 3> &location);

    /** Keeps the first @p n points (drops those of a rejected step). */
    void
    resize(const std::size_t n)
    {
      located.resize(n);
    }
    std::size_t
    size() const
    {
      return located.size();
    }

    /** The values at every added point, same on every rank. Collective. */
    std::vector<PointValues>
    evaluate() const;

    /** The centres of every metal cell, sorted by (x, y): the automatic selection's candidates. */
    std::vector<std::array<double, 3>>
    metal_cell_centres() const;

  private:
    struct Located
    {
      bool here = false;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      dealii::Point<dim> reference;
    };
    const macro::StaggeredCasting<dim> &casting;
    double ambient_pressure;
    std::vector<Located> located;
  };
} // namespace hottear::coupling
