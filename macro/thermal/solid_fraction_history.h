#pragma once

#include <deal.II/lac/trilinos_vector.h>

#include <macro/material/enthalpy_relation.h>
#include <macro/material/solidification_path.h>

#include <vector>

namespace hottear::macro
{
  /**
   * Solid fractions and solid-fraction windows whose history every metal node
   * records within the thermal model's accepted ARKode steps (docs/macro.md,
   * "Criteria within the thermal steps"): the first time g_s reaches a
   * fraction f (the CSC's 0.4, 0.9, 0.99), and the time spent with g_s in a
   * window [a, b] (the brittle range). Both are resolved inside each accepted
   * step by interpolating the integrated unknown y (the enthalpy over the
   * alloy's rho c) linearly between the step's ends, not T: y is what ARKode
   * integrates and stays close to linear within a step through the eutectic
   * plateau, where T is nearly constant and g_s jumps.
   *
   * Holds the thresholds only (per fraction and locally owned dof, in y);
   * the recorded values live in ThermalState so that save/restore and
   * checkpoints carry them.
   */
  class SolidFractionHistory
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    /**
     * The highest temperature (K) at which @p path has g_s >= @p fraction
     * (bisection on the monotone path to 1e-10 K): where a cooling node
     * first reaches it.
     */
    static double
    temperature_at(const SolidificationPath &path, const double fraction);

    /**
     * Registers g_s = @p fraction, with each owned dof's threshold
     * y = e_k(T_f) / @p reference_capacity (only dofs with @p metal_volume > 0
     * ever cross). Returns its index in ThermalState::fraction_time.
     */
    unsigned int
    add_fraction(const double fraction,
                 const SolidificationPath &path,
                 const std::vector<EnthalpyRelation> &relations,
                 const std::vector<double> &metal_volume,
                 const double reference_capacity);

    /** Registers the window [@p lower, @p upper]; its index in ThermalState::window_time. */
    unsigned int
    add_window(const double lower,
               const double upper,
               const SolidificationPath &path,
               const std::vector<EnthalpyRelation> &relations,
               const std::vector<double> &metal_volume,
               const double reference_capacity);

    unsigned int
    n_fractions() const
    {
      return fraction_thresholds.size();
    }
    unsigned int
    n_windows() const
    {
      return window_thresholds.size();
    }

    /**
     * The values at a start time @p t with owned unknowns @p y: crossing time
     * @p t where a node is already at or past a fraction, -1 elsewhere;
     * window times 0. Reinitializes @p fraction_time and @p window_time on
     * @p partition.
     */
    void
    initialize(const double t,
               const double *y,
               const Vector &partition,
               std::vector<Vector> &fraction_time,
               std::vector<Vector> &window_time) const;

    /**
     * One accepted step (@p t0, @p t1] from @p y0 to @p y1 (owned entries):
     * first crossings interpolated in y, and the time within the step spent
     * with y inside each window's [y(upper), y(lower)] (y linear in t).
     */
    void
    update(const double t0,
           const double t1,
           const double *y0,
           const double *y1,
           std::vector<Vector> &fraction_time,
           std::vector<Vector> &window_time) const;

  private:
    /** Per fraction, per owned dof: the threshold in y (-infinity: never crossed). */
    std::vector<std::vector<double>> fraction_thresholds;
    /** Per window, per owned dof: y at the upper fraction (low end) and at the lower one (high end). */
    std::vector<std::vector<std::pair<double, double>>> window_thresholds;

    static std::vector<double>
    thresholds(const double fraction,
               const SolidificationPath &path,
               const std::vector<EnthalpyRelation> &relations,
               const std::vector<double> &metal_volume,
               const double reference_capacity);
  };
} // namespace hottear::macro
