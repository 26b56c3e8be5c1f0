#include <micro/base/exceptions.h>
#include <micro/mechanics/tension_run.h>
#include <micro/mechanics/tension_stepping.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** The load path ends here (not an error): why, and how to report it. */
    struct RunEnded
    {
      TensionStatus status;
      std::string reason;
    };

    std::string
    at_step(const unsigned step, const double strain)
    {
      std::ostringstream s;
      s << "step " << step << " (strain " << strain << "): ";
      return s.str();
    }

    /** Rate of change of every channel's half-width, dh/dt = (V_b - V_a) . n / 2. */
    std::vector<double>
    closure_rates(const Topology &topology, const NetworkSolution &solution)
    {
      std::vector<double> rate(topology.n_channels());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        rate[c] =
            0.5 * (solution.grain_velocity[ch.grains[1]] - solution.grain_velocity[ch.grains[0]])
                      .dot(ch.normal);
      }
      return rate;
    }

    /** Closure-location trials allowed in one step before giving up. */
    constexpr unsigned max_location_trials = 60;
  } // namespace

  const char *
  status_name(const TensionStatus status)
  {
    switch (status)
    {
    case TensionStatus::completed:
      return "completed";
    case TensionStatus::locked:
      return "locked";
    case TensionStatus::torn:
      return "torn";
    case TensionStatus::neighbours_changed:
      return "neighbours changed";
    case TensionStatus::unbalanced:
      return "unbalanced";
    case TensionStatus::step_limit:
      return "step limit";
    }
    return "unknown";
  }

  TensionRun::TensionRun(const Topology &topology,
                         const SolidState &solid,
                         const MechanicsParameters &mechanics,
                         const TensionParameters &tension,
                         const StepParameters &steps,
                         const NetworkState &initial,
                         const BoundaryConditions &conditions,
                         const std::function<void(const TensionRecord &)> &on_step,
                         RveSolidification *solidifying,
                         const double cooling_rate,
                         RecordMaker make_record)
      : topology(topology), mechanics(mechanics), tension(tension), steps(steps),
        conditions(conditions), on_step(on_step), solidifying(solidifying),
        cooling_rate(cooling_rate), make_record(std::move(make_record)),
        system(topology, solidifying ? solidifying->solid_state() : solid, mechanics),
        state(result.final_state)
  {
    result.final_state = initial;
    t_final            = tension.final_strain / tension.strain_rate;
    dt_max             = steps.max_strain_increment / tension.strain_rate;
    closed             = 0.5 * mechanics.coalescence_distance;
    v_pull             = tension.strain_rate * topology.box.width;
    undercooling       = bridging_undercoolings(
        topology, solidifying ? solidifying->parameters().coalescence : tension.coalescence);
    held.assign(topology.n_channels(), 0);
    slid.assign(topology.n_channels(), 0);
  }

  bool
  TensionRun::is_open(const unsigned c) const
  {
    return !state.bridged[c];
  }

  void
  TensionRun::solve_at(const NetworkState &s, NetworkSolution &into)
  {
    ++result.n_solves;
    try
    {
      system.solve(s, conditions, shrinkage, into);
    }
    catch (const MechanicsError &e)
    {
      throw MechanicsError(at_step(result.n_steps, tension.strain_rate * t) + e.what());
    }
    const std::string failure = balance_failure(into, steps.balance_tolerance);
    if (!failure.empty())
      throw RunEnded{ TensionStatus::unbalanced,
                      at_step(result.n_steps, tension.strain_rate * t) + failure };
  }

  void
  TensionRun::nucleate(NetworkSolution &s)
  {
    // The channel furthest below its cavitation pressure becomes a pore,
    // then the state is solved again, until none is.
    if (!tension.cavitation)
      return;
    for (unsigned round = 0; round < topology.n_channels(); ++round)
    {
      double worst   = 0;
      unsigned which = invalid_index;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!state.bridged[c] && !is_pore(state, c))
        {
          const Channel &ch = topology.channels[c];
          const double p =
              0.5 * (s.vertex_pressure[ch.vertices[0]] + s.vertex_pressure[ch.vertices[1]]);
          const double deficit = cavitation_pressure(mechanics, s.channel_half_width[c]) - p;
          if (deficit > worst)
          {
            worst = deficit;
            which = c;
          }
        }
      if (which == invalid_index)
        return;
      if (state.pore.empty())
      {
        state.pore.assign(topology.n_channels(), 0);
        state.pore_pressure.assign(topology.n_channels(), 0);
      }
      state.pore[which]          = 1;
      state.pore_pressure[which] = cavitation_pressure(mechanics, s.channel_half_width[which]);
      result.pores.emplace_back(which, tension.strain_rate * t);
      solve_at(state, s);
    }
  }

  double
  TensionRun::pore_area(const NetworkSolution &s) const
  {
    double area = pore_supplied;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_pore(state, c))
        area += s.channel_half_width[c] *
                (system.faces().channel[c][0].length() + system.faces().channel[c][1].length());
    return area;
  }

  void
  TensionRun::record()
  {
    result.history.push_back(make_record(system, state, solution, t, result.n_steps));
    TensionRecord &r = result.history.back();
    r.n_held         = static_cast<unsigned>(std::count(held.begin(), held.end(), 1));
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      r.n_bridges -= held[c] && state.bridged[c]; // rigid contacts are no bridges
    r.n_slid_faces   = static_cast<unsigned>(result.slid_faces.size());
    r.pore_area      = pore_area(solution);
    last_pore_supply = solution.pore_supply;
    if (solidifying)
      r.temperature = solidifying->temperature();
    if (on_step)
      on_step(r);
    if (tension.observer)
      tension.observer({ result.n_steps, r.strain, state, solution, system.solid_state(), r });
  }

  std::vector<double>
  TensionRun::closing_rates() const
  {
    std::vector<double> rate = closure_rates(topology, solution);
    // A solidifying RVE's films also close by their fronts' speed v*.
    if (solidifying && !shrinkage.empty())
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        rate[c] -= shrinkage[c] / std::max(solidifying->parameters().alloy.shrinkage, 1e-300);
    return rate;
  }

  double
  TensionRun::step_bound(double dt, const std::vector<double> &rate) const
  {
    const std::vector<double> &h = solution.channel_half_width;
    const double arrived         = closed * (1 + steps.closure_tolerance);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_open(c) && rate[c] != 0)
      {
        double limit = std::numeric_limits<double>::infinity();
        if (rate[c] < 0 && !held[c] && h[c] > arrived)
          limit = (h[c] - closed) / -rate[c];
        // Closing and opening films alike (an opening pore runs away
        // exponentially: the bound resolves it until the tear is detected).
        if (steps.control != StepControl::fixed)
          limit = std::min(limit, steps.closure_fraction * h[c] / std::abs(rate[c]));
        dt = std::min(dt, limit);
      }
    return dt;
  }

  void
  TensionRun::evaluate(const double dt, Trial &trial)
  {
    trial.next  = state;
    trial.error = 0;
    if (steps.scheme == TimeScheme::forward_euler)
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        trial.next.displacement[g] += dt * solution.grain_velocity[g];
    else
    {
      NetworkState predictor = state;
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        predictor.displacement[g] += dt * solution.grain_velocity[g];
      solve_at(predictor, second);
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        trial.next.displacement[g] +=
            0.5 * dt * (solution.grain_velocity[g] + second.grain_velocity[g]);
      const std::vector<double> rate1 = closure_rates(topology, solution);
      const std::vector<double> rate2 = closure_rates(topology, second);
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (is_open(c))
          trial.error = std::max(trial.error,
                                 0.5 * dt * std::abs(rate2[c] - rate1[c]) /
                                     (steps.tolerance * solution.channel_half_width[c]));
    }
    trial.h = half_widths(topology, system.solid_state(), system.faces(), trial.next);
  }

  TensionRun::Verdict
  TensionRun::judge(Trial &trial, double &dt, Bracket &bracket)
  {
    const std::vector<double> &h1 = solution.channel_half_width;
    const unsigned n              = topology.n_channels();
    for (unsigned c = 0; c < n; ++c)
      if (is_open(c) && !(trial.h[c] > 0))
      {
        dt *= 0.5; // interpenetration
        return Verdict::reject;
      }
    if (steps.control == StepControl::adaptive && trial.error > 1)
    {
      dt *= std::max(0.2, 0.9 / std::sqrt(trial.error));
      return Verdict::reject;
    }
    // The bound on the corrected half-widths (the predictor's rate only
    // estimated it): no film loses more than f of its width.
    if (steps.control != StepControl::fixed)
    {
      double worst = 0;
      for (unsigned c = 0; c < n; ++c)
        if (is_open(c))
          worst = std::max(worst, std::abs(h1[c] - trial.h[c]) / h1[c]);
      if (worst > steps.closure_fraction * (1 + 1e-12))
      {
        dt *= std::max(0.1, 0.95 * steps.closure_fraction / worst);
        return Verdict::reject;
      }
    }
    // A held film (liquid at d/2) that this trial presses below the band
    // is a contact from the step's start on.
    pressed.clear();
    for (unsigned c = 0; c < n; ++c)
      if (is_open(c) && held[c] && trial.h[c] < closed * (1 - steps.closure_tolerance) &&
          trial.h[c] < h1[c])
        pressed.push_back(c);
    if (!pressed.empty())
      return Verdict::press;
    // Closure events: films not yet at d/2 that this trial takes below it.
    // The step is shortened until the first of them lands within the
    // tolerance band: F(dt) = min over those films of h - target changes
    // sign between the bracket's ends, and the Illinois variant of regula
    // falsi finds its root (superlinearly, where plain regula falsi stalls
    // on one side of a curved h(dt)).
    const double F   = closure_margin(trial.h);
    const double tol = steps.closure_tolerance, target = closed * (1 + 0.5 * tol);
    arrival            = closed * (1 + tol);
    const bool crossed = F < closed * (1 - tol) - target;
    const bool landed  = !crossed && F <= closed * (1 + tol) - target;
    if (!crossed && (landed || !std::isfinite(bracket.hi)))
      return Verdict::accept;
    if (crossed)
    {
      bracket.hi        = dt;
      bracket.F_hi      = F;
      bracket.true_F_hi = F;
      bracket.hi_trial  = trial;
      if (bracket.last > 0)
        bracket.F_lo *= 0.5;
      bracket.last = 1;
    }
    else
    {
      bracket.lo        = dt;
      bracket.F_lo      = F;
      bracket.true_F_lo = F;
      bracket.lo_trial  = trial;
      if (bracket.last < 0)
        bracket.F_hi *= 0.5;
      bracket.last = -1;
    }
    const double width = bracket.hi - bracket.lo;
    if (width <= 1e-12 * bracket.hi)
    {
      // Of the two ends, the trial nearer the band is taken (the first
      // trial above the band, at lo = 0, is the step's start: no step).
      if (!crossed && std::abs(bracket.true_F_hi) < std::abs(F))
      {
        std::swap(trial, bracket.hi_trial);
        dt = bracket.hi;
      }
      else if (crossed && bracket.lo > 0 && std::abs(bracket.true_F_lo) < std::abs(F))
      {
        std::swap(trial, bracket.lo_trial);
        dt = bracket.lo;
      }
      // The bracket shrank to round-off in t but the margin still jumps
      // across the band: near locking the solve resolves the half-widths
      // only to ~1e-15 m (ill-conditioned velocities). Take this trial; the
      // films within this resolution of d/2 arrive.
      arrival = std::max(closed * (1 + tol), closure_margin(trial.h) + target);
      return Verdict::accept;
    }
    dt = bracket.lo + width * bracket.F_lo / (bracket.F_lo - bracket.F_hi);
    dt = std::clamp(dt, bracket.lo + 1e-9 * width, bracket.hi - 1e-9 * width);
    return Verdict::locate;
  }

  double
  TensionRun::closure_margin(const std::vector<double> &h) const
  {
    const std::vector<double> &h1 = solution.channel_half_width;
    const double upper            = closed * (1 + steps.closure_tolerance);
    const double target           = closed * (1 + 0.5 * steps.closure_tolerance);
    double F                      = std::numeric_limits<double>::infinity();
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_open(c) && !held[c] && h1[c] > upper)
        F = std::min(F, h[c] - target);
    return F;
  }

  void
  TensionRun::accept(const double dt, Trial &trial)
  {
    const std::vector<double> &h1 = solution.channel_half_width;
    const double upper            = arrival;
    t += dt;
    ++result.n_steps;
    const double strain = tension.strain_rate * t;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (!is_open(c))
        continue;
      result.max_film_loss = std::max(result.max_film_loss, (h1[c] - trial.h[c]) / h1[c]);
      if (held[c])
      {
        // A held film (liquid while nothing presses it) that the grains
        // press at d/2 becomes a rigid contact: it cannot thin further.
        if (trial.h[c] <= h1[c] && trial.h[c] <= upper)
          trial.next.bridged[c] = 1;
        continue;
      }
      if (h1[c] <= closed * (1 + steps.closure_tolerance) || trial.h[c] > upper)
        continue;
      // Arrived at d/2: the coalescence rule (spec section 2).
      result.max_closure_error =
          std::max(result.max_closure_error, std::abs(trial.h[c] - closed) / closed);
      // Pressed to d/2, both kinds stop moving relative to each other (a
      // held film is a rigid contact while pressed, docs/theory.md); only
      // attractive ones are bridges.
      trial.next.bridged[c] = 1;
      if (undercooling[c] > 0)
      {
        held[c] = 1;
        result.held.emplace_back(c, strain);
      }
      else
        result.closures.emplace_back(c, strain);
    }
    state = std::move(trial.next);
    if (solidifying)
      solidify(dt);
  }

  void
  TensionRun::solidify(const double dt)
  {
    // The structure keeps solidifying: the triangles see the films as
    // deformed (the coalescence rule on the total half-width), new solid,
    // coalescence bridges, a fresh layout at the next solve.
    solidifying->advance(solidifying->temperature() + cooling_rate * dt,
                         dt,
                         mechanical_openings(topology, state),
                         steps.closure_tolerance);
    system.set_solid_state(solidifying->solid_state());
    shrinkage           = solidifying->shrinkage_velocities();
    const double strain = tension.strain_rate * t;
    const double upper  = closed * (1 + steps.closure_tolerance);
    const std::vector<double> h =
        half_widths(topology, system.solid_state(), system.faces(), state);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (held[c] && solidifying->bridged()[c])
      {
        held[c]          = 0; // its Delta T_b has passed: a bridge now
        state.bridged[c] = 1;
        result.closures.emplace_back(c, strain);
        continue;
      }
      if (!is_open(c) || held[c])
        continue;
      if (solidifying->bridged()[c])
      {
        state.bridged[c] = 1;
        result.closures.emplace_back(c, strain);
      }
      else if (h[c] <= upper)
      {
        // Closed by solidification (and deformation): a repulsive boundary
        // waiting for its undercooling, a liquid film until pressed.
        held[c] = 1;
        result.held.emplace_back(c, strain);
      }
    }
  }

  void
  TensionRun::check_load_path()
  {
    // Tearing: grains far faster than the pull are no longer held by the
    // load path (pores cut it, docs/theory.md); the record of this moment
    // is kept, the run stops.
    if (!(steps.tear_velocity_ratio > 0))
      return;
    double fastest = 0;
    unsigned which = 0;
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      if (solution.grain_velocity[g].norm() > fastest)
      {
        fastest = solution.grain_velocity[g].norm();
        which   = g;
      }
    if (fastest > steps.tear_velocity_ratio * v_pull)
    {
      std::ostringstream m;
      m << "the RVE has torn at strain " << tension.strain_rate * t << ": grain " << which
        << " moves at " << fastest << " m/s, " << fastest / v_pull
        << " times the pull velocity (the load path no longer resists the imposed motion)";
      result.torn_strain = tension.strain_rate * t;
      throw RunEnded{ TensionStatus::torn, m.str() };
    }
  }

  double
  TensionRun::take_step(double dt)
  {
    Trial trial;
    Bracket fresh;
    fresh.F_lo      = closure_margin(solution.channel_half_width);
    Bracket bracket = fresh;
    for (unsigned located = 0;;)
    {
      evaluate(dt, trial);
      const Verdict verdict = judge(trial, dt, bracket);
      if (verdict == Verdict::accept)
        break;
      if (verdict == Verdict::press)
      {
        for (const unsigned c : pressed)
          state.bridged[c] = 1;
        solve_at(state, solution);
        fresh.F_lo = closure_margin(solution.channel_half_width);
        bracket    = fresh;
        dt         = step_bound(dt, closing_rates());
        ++result.n_located;
        continue;
      }
      if (verdict == Verdict::reject)
      {
        ++result.n_rejected;
        bracket = fresh;
      }
      else if (++result.n_located, ++located > max_location_trials)
        throw MechanicsError(at_step(result.n_steps, tension.strain_rate * t) +
                             "a closure could not be located within the closure tolerance");
      if (dt < 1e-14 * t_final)
        throw MechanicsError(at_step(result.n_steps, tension.strain_rate * t) +
                             "the step length underflowed: films close faster than the step "
                             "control can follow");
    }
    dt_next = steps.control == StepControl::adaptive
                  ? dt * std::min(2.0, 0.9 / std::sqrt(std::max(trial.error, 1e-4)))
                  : dt_max;
    accept(dt, trial);
    const std::vector<char> slid_now =
        faces_slid_past(topology, system.solid_state(), system.faces(), state);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (slid_now[c] && !slid[c])
      {
        slid[c] = 1;
        result.slid_faces.emplace_back(c, tension.strain_rate * t);
      }
    const std::string too_far = slid_too_far(topology,
                                             system.solid_state(),
                                             system.faces(),
                                             state,
                                             mechanics.material.mean_grain_diameter);
    if (!too_far.empty())
      throw RunEnded{ TensionStatus::neighbours_changed,
                      at_step(result.n_steps, tension.strain_rate * t) + too_far };
    solve_at(state, solution);
    last_step = dt;
    return dt;
  }

  double
  TensionRun::worst_deficit(const NetworkSolution &s) const
  {
    double worst = -std::numeric_limits<double>::infinity();
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!state.bridged[c] && !is_pore(state, c))
      {
        const Channel &ch = topology.channels[c];
        const double p_c  = cavitation_pressure(mechanics, s.channel_half_width[c]);
        const double p =
            0.5 * (s.vertex_pressure[ch.vertices[0]] + s.vertex_pressure[ch.vertices[1]]);
        worst = std::max(worst, (p_c - p) / std::abs(p_c));
      }
    return worst;
  }

  TensionRun::Snapshot
  TensionRun::snapshot() const
  {
    return { state,
             solution,
             t,
             dt_next,
             result.n_steps,
             result.closures.size(),
             result.held.size(),
             result.slid_faces.size(),
             result.max_film_loss,
             result.max_closure_error,
             held,
             slid };
  }

  void
  TensionRun::restore(const Snapshot &s)
  {
    state          = s.state;
    solution       = s.solution;
    t              = s.t;
    dt_next        = s.dt_next;
    result.n_steps = s.n_steps;
    result.closures.resize(s.n_closures);
    result.held.resize(s.n_held);
    result.slid_faces.resize(s.n_slid);
    result.max_film_loss     = s.max_film_loss;
    result.max_closure_error = s.max_closure_error;
    held                     = s.held;
    slid                     = s.slid;
  }

  TensionResult
  TensionRun::run()
  {
    const auto start  = std::chrono::steady_clock::now();
    const auto finish = [&]()
    {
      result.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      result.assembly_seconds = system.assembly_seconds();
      result.solver           = system.solver_statistics();
      return result;
    };
    const auto end = [&](const TensionStatus status, const std::string &reason)
    {
      result.ended_early = true;
      result.status      = status;
      result.end_reason  = reason;
    };

    try
    {
      // Films that start at d/2 (held by the solidification) follow the rule at once.
      const std::vector<double> h0 =
          half_widths(topology, system.solid_state(), system.faces(), state);
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (is_open(c) && h0[c] <= closed * (1 + steps.closure_tolerance))
        {
          // Held there by the solidification: repulsive films stay liquid
          // until the grains press them (then rigid contacts, accept()).
          if (undercooling[c] > 0)
          {
            held[c] = 1;
            result.held.emplace_back(c, 0.);
          }
          else
          {
            state.bridged[c] = 1;
            result.closures.emplace_back(c, 0.);
          }
        }
      solve_at(state, solution);
      nucleate(solution);
    }
    catch (const LockedError &e)
    {
      end(TensionStatus::locked, e.what());
      return finish();
    }
    catch (const RunEnded &e)
    {
      end(e.status, e.reason);
      return finish();
    }
    record();

    dt_next = steps.control == StepControl::adaptive ? 0.1 * dt_max : dt_max;
    try
    {
      while (t < t_final * (1 - 1e-12))
      {
        if (result.n_steps >= steps.max_steps)
          throw RunEnded{ TensionStatus::step_limit, "the step limit was reached" };
        // Cavitating runs locate the nucleation of the next pore as well:
        // a step that takes a film's pressure below its p_c by more than
        // the tolerance is undone and shortened (the pore would otherwise
        // start from an overshoot that jumps the grains' velocities).
        const bool locate_pores = tension.cavitation && !solidifying;
        const Snapshot before   = locate_pores ? snapshot() : Snapshot();
        double dt               = step_bound(std::min(dt_next, t_final - t), closing_rates());
        const double G_start    = locate_pores ? worst_deficit(solution) : 0.;
        for (unsigned located = 0;; ++located)
        {
          const double taken = take_step(dt);
          if (!locate_pores)
            break;
          const double G = worst_deficit(solution);
          if (G <= steps.nucleation_tolerance || located >= max_location_trials)
            break;
          restore(before);
          ++result.n_located;
          // Linear in the deficit from the step's start (<= 0) to here.
          dt = taken * std::clamp((0 - G_start) / (G - G_start), 1e-6, 1 - 1e-6);
        }
        const double end_pore_supply = solution.pore_supply; // before this step's nucleations
        nucleate(solution);
        pore_supplied += 0.5 * last_step * (last_pore_supply + end_pore_supply);
        record();
        check_load_path();
      }
    }
    catch (const LockedError &e)
    {
      std::ostringstream m;
      m << e.what() << " at strain " << tension.strain_rate * t;
      end(TensionStatus::locked, m.str());
    }
    catch (const RunEnded &e)
    {
      end(e.status, e.reason);
    }
    result.final_solution = solution;
    return finish();
  }
} // namespace hottear::micro
