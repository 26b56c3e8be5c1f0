#pragma once

#include <micro/base/box.h>

#include <array>
#include <vector>

namespace hottear::micro
{
  /**
   * What is imposed on one side of a box RVE (spec granular-model.md
   * section 4). Grain velocities and liquid pressures not imposed are
   * free; a side without imposed pressure exchanges no liquid (zero flux,
   * in the frame of the grains).
   */
  struct SideCondition
  {
    /**
     * Impose the velocity component of the boundary grains normal to this
     * side (V_X on left/right, V_Y on bottom/top; global components, m/s).
     * The force needed to do so is the side's reaction.
     */
    bool   fix_velocity = false;
    double velocity     = 0;
    /** Impose the liquid pressure at the vertices on this side (ideal feeding), Pa. */
    bool   fix_pressure = false;
    double pressure     = 0;
    /** Pressure acting on the boundary faces of the grains on this side: a force -p L_b n, Pa. */
    double grain_pressure = 0;
  };

  /** How essential conditions (imposed velocity or pressure) enter the linear system. */
  enum class ConstraintMethod
  {
    /** Imposed unknowns leave the system; their columns go to the right-hand side. */
    elimination,
    /** Imposed unknowns stay; a large diagonal term enforces them (the source's method). */
    penalty
  };

  /**
   * Drained (the RVE exchanges liquid with the macro scale at the mean
   * pressure P) or undrained (no exchange: only the deviatoric part of D
   * can be imposed; the mean pressure is a result).
   */
  enum class MacroFeeding
  {
    drained,
    undrained
  };

  /** How the liquid supply of a drained periodic RVE enters its vertices (docs/theory.md section 11). */
  enum class SupplyRule
  {
    /** In proportion to each vertex's share of the liquid area (half of each film's 2 h L). */
    liquid_area,
    /** The same amount at every liquid vertex (the alternative compared in docs/theory.md). */
    per_vertex
  };

  /**
   * A macroscopic load on a periodic RVE (spec section 4, "Macroscopic
   * load"): grain velocities V = D x + a periodic fluctuation (grain 0's
   * cluster at rest: the translation is free), the mean liquid pressure P.
   */
  struct MacroLoad
  {
    /** Off: a periodic RVE accepts fixed grains only. */
    bool active = false;
    /** Symmetric macroscopic strain rate D, 1/s (the spin is not applied: grains do not rotate). */
    Eigen::Matrix2d strain_rate = Eigen::Matrix2d::Zero();
    /** Macroscopic liquid pressure P, Pa: the weighted mean liquid pressure (drained). */
    double pressure = 0;
    MacroFeeding feeding = MacroFeeding::drained;
    SupplyRule supply    = SupplyRule::liquid_area;
  };

  /** Everything imposed on a grain network for one solve. */
  struct BoundaryConditions
  {
    /** Per side, indexed by Side (box RVEs; ignored for periodic ones). */
    std::array<SideCondition, 4> sides;
    /** All grains at rest (permeability): no velocity unknowns at all. */
    bool fix_all_grains = false;
    /**
     * Mean liquid pressure gradient, Pa/m (periodic RVEs): the pressure is
     * this linear field plus a periodic fluctuation.
     */
    Point pressure_gradient = Point::Zero();
    /** Pressure of vertices with no other reference (sealed pockets, the periodic datum), Pa. */
    double reference_pressure = 0;
    /**
     * Natural conditions: liquid supplied to each vertex from outside,
     * m^2/s per unit depth (empty: none). Ignored at imposed-pressure vertices.
     */
    std::vector<double> vertex_supply;
    /** Natural conditions: external force on each grain, N/m (empty: none). */
    std::vector<Point> grain_force;
    /** Periodic RVEs: the macroscopic load (moving grains). */
    MacroLoad macro;

    SideCondition &
    operator[](const Side s)
    {
      return sides[static_cast<unsigned>(s)];
    }
    const SideCondition &
    operator[](const Side s) const
    {
      return sides[static_cast<unsigned>(s)];
    }
  };
} // namespace hottear::micro
