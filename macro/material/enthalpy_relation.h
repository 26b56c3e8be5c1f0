#pragma once

#include <macro/material/solidification_path.h>

namespace hottear::macro
{
  /**
   * The volumetric enthalpy of one node of the mesh as a function of its
   * temperature, e(T) = C T + Λ (1 - g_s(T)) (docs/macro.md, eq. 6), where C
   * (J/m^3/K) is the node's sensible heat capacity and Λ (J/m^3) its latent
   * heat, both averaged over the materials that share the node (a node on the
   * metal/mould interface has a share of each). e is strictly increasing, so
   * it can be inverted; the inversion is what the enthalpy formulation needs.
   *
   * Holds a pointer to the path, which must outlive this object.
   */
  class EnthalpyRelation
  {
  public:
    EnthalpyRelation() = default;
    EnthalpyRelation(const double sensible_capacity,
                     const double latent_capacity,
                     const SolidificationPath *path);

    /** e(T), J/m^3. */
    double
    enthalpy(const double temperature) const;

    /** de/dT = C - Λ dg_s/dT, J/m^3/K (the apparent heat capacity). */
    double
    apparent_capacity(const double temperature) const;

    /**
     * T such that e(T) = @p enthalpy, to 1e-12 relative (safeguarded Newton
     * iteration inside the bracket [(e - Λ)/C, e/C]).
     */
    double
    temperature(const double enthalpy) const;

    /** Solid fraction at temperature T (0 if the node has no metal). */
    double
    solid_fraction(const double temperature) const;

  private:
    double sensible_capacity       = 1.;
    double latent_capacity         = 0.;
    const SolidificationPath *path = nullptr;
  };
} // namespace hottear::macro
