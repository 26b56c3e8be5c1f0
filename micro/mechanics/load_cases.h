#pragma once

#include <micro/coalescence/coalescence.h>
#include <micro/mechanics/network_system.h>
#include <micro/mechanics/step_parameters.h>
#include <micro/mechanics/step_record.h>
#include <micro/solidification/rve_solidification.h>

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hottear::micro
{
  /** The tension test of spec section 4. */
  struct TensionParameters
  {
    /** Imposed strain rate eps_dot: the right side moves at eps_dot L_V, 1/s. */
    double strain_rate = 4e-3;
    /** Engineering strain at which the load path ends. */
    double final_strain = 0.04;
    /** Ideal feeding (liquid pressure P_0 imposed at the top) or none (no flux at the top). */
    bool ideal_feeding = true;
    /** Pressure P_0 on the top side (on its grains, and on the liquid when fed), Pa. */
    double pressure = 0;
    /**
     * Pore nucleation (spec section 6): after each accepted step, the liquid
     * channel whose mean pressure lies furthest below its cavitation
     * pressure p_gas - I/h becomes a pore, and the step is solved again,
     * until no channel is below (MechanicsParameters::impregnation_factor,
     * pore_gas_pressure). Off: pressures may fall without bound.
     */
    bool cavitation = false;
    /**
     * Grain-boundary data of the coalescence rule for films pressed to d/2
     * (spec section 2): attractive boundaries bridge, repulsive ones stay
     * films until the temperature has fallen their Delta T_b (never, at a
     * frozen structure). Its coalescence_distance is not used
     * (MechanicsParameters::coalescence_distance is d). A solidifying run
     * takes the solidification's parameters instead.
     */
    CoalescenceParameters coalescence;
    /** Called at the start and after every accepted step (pictures, output); optional. */
    std::function<void(const TensionStep &)> observer;
  };

  /** The boundary conditions of the tension test at strain rate and pressure of @p p. */
  BoundaryConditions
  tension_conditions(const Box &box, const TensionParameters &p);

  /**
   * Runs the tension test from @p initial (usually reference_state) to the
   * final strain, or until the RVE locks. @p on_step, when set, sees every
   * record as it is made. With @p solidifying the RVE keeps cooling at
   * @p cooling_rate (K/s) during the load: after every step its triangles
   * advance, its bridges join the mechanical ones, the faces follow the new
   * solid and the shrinkage velocities beta v* enter the next solve (the
   * Heun predictor uses the solid of the step's start). Throws
   * MechanicsError (with the step and strain) when a solve fails.
   */
  TensionResult
  run_tension_test(const Topology &topology,
                   const SolidState &solid,
                   const MechanicsParameters &mechanics,
                   const TensionParameters &tension,
                   const StepParameters &steps,
                   const NetworkState &initial,
                   const std::function<void(const TensionRecord &)> &on_step = {},
                   RveSolidification *solidifying                            = nullptr,
                   double cooling_rate                                       = 0);

  /** The permeability tensor of an RVE with its grains at rest. */
  struct PermeabilityResult
  {
    /** K (m^2, per unit depth): column d is the response to a pressure drop along d. */
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
    /** Box RVEs: K_dd from the flux through the inlet side (equals K(d, d) from the volume
     * average). */
    Eigen::Vector2d K_from_boundary_flux = Eigen::Vector2d::Zero();
    double mass_imbalance                = 0;
    double backward_error                = 0;
    unsigned n_sealed_pockets            = 0;
  };

  /**
   * Darcy permeability K = mu Q L / (dP A) per unit depth: grains fixed, a
   * pressure difference @p pressure_drop across the RVE in X and then in Y
   * (box: imposed on opposite sides, the others closed; periodic: a mean
   * gradient). Mean fluxes are volume averages over the channels and
   * boundary films. Only the columns of @p directions are computed (the
   * others stay zero). Channels flagged in @p bridged (one per channel, or
   * empty) are solid and carry no flow.
   */
  PermeabilityResult
  compute_permeability(const Topology &topology,
                       const SolidState &solid,
                       const MechanicsParameters &mechanics,
                       double pressure_drop                  = 1.0,
                       const std::array<bool, 2> &directions = { { true, true } },
                       const std::vector<char> &bridged      = {});

  /** Permeability of a regular hexagonal array, (s^2/12)(1 - sqrt g)^3 / sqrt g (spec section 6).
   */
  double
  hexagonal_permeability(double spacing, double g);
} // namespace hottear::micro
