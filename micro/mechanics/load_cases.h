#pragma once

#include <micro/coalescence/coalescence.h>
#include <micro/mechanics/network_system.h>
#include <micro/solidification/rve_solidification.h>

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hottear::micro
{
  struct TensionRecord;

  /**
   * What an observer of the tension test sees at the start (step 0) and
   * after every accepted step. The references live only during the call.
   */
  struct TensionStep
  {
    /** Accepted steps so far (0: the initial state). */
    unsigned step;
    double strain;
    const NetworkState &state;
    const NetworkSolution &solution;
    /** The solid fractions in use (they change when the RVE solidifies during the load). */
    const SolidState &solid;
    const TensionRecord &record;
  };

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

  /** How grain positions advance between solves. */
  enum class TimeScheme
  {
    /** u += dt V(u): one solve per step. */
    forward_euler,
    /** Heun's explicit trapezoidal rule: two solves per step, second order. */
    heun
  };

  /** How the step length is chosen. */
  enum class StepControl
  {
    /** Constant strain increment (shortened only to land on closure events). */
    fixed,
    /** No closing film loses more than closure_fraction of its half-width per step. */
    closure,
    /** Error-controlled (Heun + embedded Euler), relative to the film widths; closure bound as a guard. */
    adaptive
  };

  struct StepParameters
  {
    /** Heun + closure 0.3: the best error per run time measured (docs/benchmarks.md). */
    TimeScheme scheme   = TimeScheme::heun;
    StepControl control = StepControl::closure;
    /** Largest strain increment per step (the step of `fixed`). */
    double max_strain_increment = 1e-3;
    /** Largest relative closure of a film per step (closure; guard of adaptive). */
    double closure_fraction = 0.3;
    /** Relative local error per step of the film half-widths (adaptive). */
    double tolerance = 1e-2;
    /** Give up after this many steps. */
    unsigned max_steps = 1000000;
    /**
     * Relative tolerance of the closure events: a film bridges (or is held)
     * when its half-width lies within d/2 (1 +- closure_tolerance); a step
     * that would take a film further below d/2 is shortened to the event.
     */
    double closure_tolerance = 1e-7;
    /**
     * Pore nucleation events (cavitating runs): a step that takes a film's
     * pressure below its p_c by more than this fraction of |p_c| is undone
     * and shortened to the nucleation.
     */
    double nucleation_tolerance = 1e-6;
    /** Largest relative mass or force imbalance of any row accepted after a solve. */
    double balance_tolerance = 1e-10;
    /**
     * Tearing (spec section 6, docs/theory.md): the RVE is torn when some
     * grain moves faster than this multiple of the pull velocity eps_dot L_V
     * (the load path no longer controls the motion). 0: never.
     */
    double tear_velocity_ratio = 100;
  };

  /** How a tension test ended. */
  enum class TensionStatus
  {
    /** The final strain was reached. */
    completed,
    /** A rigid cluster spans sides with different imposed velocities. */
    locked,
    /** The load path no longer resists the imposed motion (StepParameters::tear_velocity_ratio). */
    torn,
    /** Faces slid past each other: the channel list would need revising. */
    neighbours_changed,
    /** The balances of a solve could not be restored to StepParameters::balance_tolerance. */
    unbalanced,
    /** StepParameters::max_steps was reached. */
    step_limit
  };

  /** "completed", "locked", "torn", "neighbours changed", "unbalanced", "step limit". */
  const char *
  status_name(TensionStatus status);

  /** One row of history.csv. */
  struct TensionRecord
  {
    double time   = 0;
    double strain = 0;
    /**
     * Total stress (docs/theory.md section 7, "Stresses"), Pa, positive in
     * tension: the force applied through a side per unit of its current
     * length (right_length), grains (the constraint reaction) and liquid
     * (the films and gaps beside the side) together. xx on the pulled
     * (right) side, the work-conjugate of the imposed pull:
     * (stress_xx + P_0) right_length V_pull = dissipation.
     */
    double stress_xx = 0;
    /** Minus the total Y force on the bottom side per unit of its current length, Pa. */
    double stress_yy = 0;
    /**
     * Shear traction on the sides, Pa: zero, since no side imposes a
     * tangential motion (the symmetry planes let their grains slide).
     */
    double stress_xy = 0;
    /**
     * Terzaghi effective stress sigma' = sigma + P_0 I, Pa: what the solid
     * skeleton carries beyond the hydrostatic pressure P_0; unchanged by a
     * uniform shift of P_0; effective_stress_xx right_length V_pull = dissipation.
     */
    double effective_stress_xx = 0, effective_stress_yy = 0, effective_stress_xy = 0;
    /**
     * Current lengths of the right and bottom sides the stresses are per,
     * m: their boundary faces and the gaps between them
     * (NetworkSolution::side_length).
     */
    double right_length = 0, bottom_length = 0;
    unsigned n_clusters = 0;
    /** Solid bridges (held repulsive films not counted). */
    unsigned n_bridges  = 0;
    /** Repulsive films held at d/2 as contacts (rigid, like bridges, but liquid). */
    unsigned n_held = 0;
    /** Channels whose faces no longer overlap (slid past their own length). */
    unsigned n_slid_faces = 0;
    unsigned n_steps    = 0;
    double min_pressure = 0, max_pressure = 0;
    /** Cavitation pressure p_gas - I/h of the widest liquid film (pc_max), Pa. */
    double widest_cavitation_pressure = 0;
    /** Liquid channels whose mean pressure is below their cavitation pressure. */
    unsigned n_cavitating = 0;
    /** Channels holding a pore. */
    unsigned n_pores = 0;
    /**
     * Gas area of the pores, m^2 per unit depth: their channels (h (L_a +
     * L_b) each) plus the liquid they pushed into the network since they
     * nucleated (NetworkSolution::pore_supply integrated over time).
     */
    double pore_area = 0;
    /** Dissipation rate, W/m. */
    double dissipation = 0;
    /** Liquid area sum 2 h L over liquid channels (not bridges, not pores), m^2 per unit depth. */
    double liquid_area = 0;
    /** Liquid fed through the boundary per unit time, m^2/s. */
    double feeding_rate = 0;
    double backward_error = 0;
    double mass_imbalance = 0, force_imbalance = 0;
    /** Mean solid fraction of the RVE. */
    double solid_fraction = 0;
    /** Temperature of a solidifying RVE, K (NaN at a frozen structure). */
    double temperature = std::numeric_limits<double>::quiet_NaN();
  };

  struct TensionResult
  {
    std::vector<TensionRecord> history;
    NetworkState final_state;
    NetworkSolution final_solution;
    /** The load path ended before the final strain (locked RVE, neighbours changed). */
    bool ended_early = false;
    /** Why it ended early, empty otherwise. */
    std::string end_reason;
    TensionStatus status = TensionStatus::completed;
    /** Strain at which the RVE tore (status torn), NaN otherwise. */
    double torn_strain = std::numeric_limits<double>::quiet_NaN();
    /**
     * Steps taken, rejected (interpenetration, closure bound, error) and
     * shortened to locate a closure event; solves.
     */
    unsigned n_steps = 0, n_rejected = 0, n_located = 0, n_solves = 0;
    /** Strain at which each bridge formed, in order. */
    std::vector<std::pair<unsigned, double>> closures;
    /** Repulsive films that reached d/2 and are held there (channel, strain), in order. */
    std::vector<std::pair<unsigned, double>> held;
    /** Largest |h - d/2| / (d/2) of a film when it bridged or was held. */
    double max_closure_error = 0;
    /** Largest fraction of its half-width a liquid film lost in an accepted step. */
    double max_film_loss = 0;
    /**
     * Channels whose faces slid past each other (no overlap left: the
     * trigger of a neighbour revision), with the strain, in order.
     */
    std::vector<std::pair<unsigned, double>> slid_faces;
    /** Channel and strain of each pore nucleation, in order. */
    std::vector<std::pair<unsigned, double>> pores;
    double wall_seconds = 0;
    double assembly_seconds = 0;
    SolverStatistics solver;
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
                   RveSolidification *solidifying                             = nullptr,
                   double cooling_rate                                         = 0);

  /** The permeability tensor of an RVE with its grains at rest. */
  struct PermeabilityResult
  {
    /** K (m^2, per unit depth): column d is the response to a pressure drop along d. */
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
    /** Box RVEs: K_dd from the flux through the inlet side (equals K(d, d) from the volume average). */
    Eigen::Vector2d K_from_boundary_flux = Eigen::Vector2d::Zero();
    double mass_imbalance = 0;
    double backward_error = 0;
    unsigned n_sealed_pockets = 0;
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

  /** Permeability of a regular hexagonal array, (s^2/12)(1 - sqrt g)^3 / sqrt g (spec section 6). */
  double
  hexagonal_permeability(double spacing, double g);
} // namespace hottear::micro
