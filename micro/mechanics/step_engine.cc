#include <micro/base/exceptions.h>
#include <micro/mechanics/step_engine.h>
#include <micro/mechanics/step_engine_detail.h>
#include <micro/mechanics/tension_stepping.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hottear::micro
{
  using step_engine_detail::at_step;
  using step_engine_detail::closure_rates;
  using step_engine_detail::max_location_trials;
  using step_engine_detail::RunEnded;

  namespace
  {
    /** Periodic RVE under a macroscopic load: dG/dt = D (I + G) (docs/theory.md section 11). */
    Eigen::Matrix2d
    gradient_rate(const BoundaryConditions &conditions, const Eigen::Matrix2d &G)
    {
      return conditions.macro.strain_rate * (Eigen::Matrix2d::Identity() + G);
    }
  } // namespace

  const char *
  status_name(const RunStatus status)
  {
    switch (status)
    {
    case RunStatus::completed:
      return "completed";
    case RunStatus::locked:
      return "locked";
    case RunStatus::torn:
      return "torn";
    case RunStatus::neighbours_changed:
      return "neighbours changed";
    case RunStatus::unbalanced:
      return "unbalanced";
    case RunStatus::step_limit:
      return "step limit";
    }
    return "unknown";
  }

  StepEngine::StepEngine(const Topology &topology,
                         const SolidState &solid,
                         const MechanicsParameters &mechanics,
                         const StepParameters &steps,
                         const LoadCase &load,
                         const NetworkState &initial,
                         EngineOptions options)
      : topology(topology), mechanics(mechanics), steps(steps), load(load),
        options(std::move(options)),
        system(topology,
               this->options.solidifying ? this->options.solidifying->solid_state() : solid,
               mechanics),
        state(s.result.final_state)
  {
    s.result.final_state = initial;
    closed               = 0.5 * mechanics.coalescence_distance;
    v_pull               = load.velocity_scale();
    undercooling         = bridging_undercoolings(topology,
                                          this->options.solidifying
                                                      ? this->options.solidifying->parameters().coalescence
                                                      : this->options.coalescence);
    s.held.assign(topology.n_channels(), 0);
    s.slid.assign(topology.n_channels(), 0);
  }

  void
  StepEngine::set_cooling_rate(const double rate)
  {
    options.cooling_rate = rate;
  }

  bool
  StepEngine::is_open(const unsigned c) const
  {
    return !state.bridged[c];
  }

  void
  StepEngine::solve_at(const NetworkState &network, NetworkSolution &into, const double time)
  {
    // A trial state (a predictor) cavitates a copy; the engine's state keeps its pores.
    const bool own        = &network == &state;
    NetworkState cavitated;
    const NetworkState *current = &network;
    for (unsigned round = 0;; ++round)
    {
      ++s.result.n_solves;
      try
      {
        system.solve(*current, load.conditions(time), s.shrinkage, into);
      }
      catch (const MechanicsError &e)
      {
        throw MechanicsError(at_step(s.result.n_steps, strain(), s.t) + e.what());
      }
      const std::string failure = balance_failure(into, steps.balance_tolerance);
      if (failure.empty())
        return;
      // A sealed pocket's volume rate is not enforced by its pinned level
      // (docs/theory.md section 7): growing, its liquid cavitates, since no
      // finite pressure keeps it full; shrinking, the incompressible liquid
      // stops the motion imposed on its enclosure.
      const unsigned v = into.worst_mass_vertex;
      const bool pocket = v < into.sealed_root.size() && into.sealed_root[v] == v &&
                          into.mass_imbalance > steps.balance_tolerance;
      if (pocket && into.sealed_supply[v] < 0)
        throw RunEnded{ RunStatus::locked,
                        at_step(s.result.n_steps, strain(), s.t) +
                            "the RVE has locked: a sealed liquid pocket (vertex " +
                            std::to_string(v) +
                            ") must shrink, and its liquid cannot leave" };
      const unsigned c = pocket ? cavitating_pocket_film(*current, into) : invalid_index;
      if (c == invalid_index || round >= topology.n_channels())
        throw RunEnded{ RunStatus::unbalanced, at_step(s.result.n_steps, strain(), s.t) + failure };
      NetworkState &target = own ? state : cavitated;
      if (!own && current != &cavitated)
        cavitated = network;
      if (target.pore.empty())
      {
        target.pore.assign(topology.n_channels(), 0);
        target.pore_pressure.assign(topology.n_channels(), 0);
      }
      target.pore[c]          = 1;
      target.pore_pressure[c] = cavitation_pressure(mechanics, into.channel_half_width[c]);
      if (own)
        s.result.pores.emplace_back(c, strain());
      current = &target;
    }
  }

  unsigned
  StepEngine::cavitating_pocket_film(const NetworkState &network, const NetworkSolution &solved) const
  {
    // The widest film of the pocket has the highest p_c: it cavitates first.
    const unsigned root = solved.worst_mass_vertex;
    unsigned which      = invalid_index;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const auto &ends = topology.channels[c].vertices;
      if (network.bridged[c] || is_pore(network, c) || solved.sealed_root[ends[0]] != root ||
          solved.sealed_root[ends[1]] != root)
        continue;
      if (which == invalid_index || solved.channel_half_width[c] > solved.channel_half_width[which])
        which = c;
    }
    return which;
  }

  void
  StepEngine::record()
  {
    auto &history = s.result.history;
    if (options.history_limit > 0 && history.size() >= options.history_limit)
      history.erase(history.begin(), history.end() - (options.history_limit - 1));
    history.push_back(load.record(system, state, s.solution, s.t, s.result.n_steps));
    StepRecord &r = s.result.history.back();
    r.n_held      = static_cast<unsigned>(std::count(s.held.begin(), s.held.end(), 1));
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      r.n_bridges -= s.held[c] && state.bridged[c]; // rigid contacts are no bridges
    r.n_slid_faces     = static_cast<unsigned>(s.result.slid_faces.size());
    r.pore_area        = pore_area(s.solution);
    s.last_pore_supply = s.solution.pore_supply;
    if (options.solidifying)
      r.temperature = options.solidifying->temperature();
    if (options.on_step)
      options.on_step(r);
    if (options.observer)
      options.observer({ s.result.n_steps, r.strain, state, s.solution, system.solid_state(), r });
  }

  std::vector<double>
  StepEngine::closing_rates() const
  {
    const BoundaryConditions &conditions = load.conditions(s.t);
    const Eigen::Matrix2d image          = gradient_rate(conditions, state.displacement_gradient);
    std::vector<double> rate =
        closure_rates(topology, s.solution, conditions.macro.active ? &image : nullptr);
    // A solidifying RVE's films also close by their fronts' speed v*.
    if (options.solidifying && !s.shrinkage.empty())
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        rate[c] -=
            s.shrinkage[c] / std::max(options.solidifying->parameters().alloy.shrinkage, 1e-300);
    return rate;
  }

  double
  StepEngine::step_bound(double dt, const std::vector<double> &rate) const
  {
    const std::vector<double> &h = s.solution.channel_half_width;
    const double arrived         = closed * (1 + steps.closure_tolerance);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_open(c) && rate[c] != 0)
      {
        double limit = std::numeric_limits<double>::infinity();
        if (rate[c] < 0 && !s.held[c] && h[c] > arrived)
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
  StepEngine::evaluate(const double dt, Trial &trial)
  {
    trial.next  = state;
    trial.error = 0;
    // A macroscopic load also moves the periodic cell: F = I + G, dF/dt = D F.
    const BoundaryConditions &conditions = load.conditions(s.t);
    const bool macro                     = conditions.macro.active;
    const Eigen::Matrix2d image          = gradient_rate(conditions, state.displacement_gradient);
    if (steps.scheme == TimeScheme::forward_euler)
    {
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        trial.next.displacement[g] += dt * s.solution.grain_velocity[g];
      if (macro)
        trial.next.displacement_gradient += dt * image;
    }
    else
    {
      NetworkState predictor = state;
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        predictor.displacement[g] += dt * s.solution.grain_velocity[g];
      if (macro)
        predictor.displacement_gradient += dt * image;
      solve_at(predictor, second, s.t + dt);
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        trial.next.displacement[g] +=
            0.5 * dt * (s.solution.grain_velocity[g] + second.grain_velocity[g]);
      const Eigen::Matrix2d image2 = gradient_rate(conditions, predictor.displacement_gradient);
      if (macro)
        trial.next.displacement_gradient += 0.5 * dt * (image + image2);
      const std::vector<double> rate1 = closure_rates(topology, s.solution, macro ? &image : nullptr);
      const std::vector<double> rate2 = closure_rates(topology, second, macro ? &image2 : nullptr);
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (is_open(c))
          trial.error = std::max(trial.error,
                                 0.5 * dt * std::abs(rate2[c] - rate1[c]) /
                                     (steps.tolerance * s.solution.channel_half_width[c]));
    }
    trial.h = half_widths(topology, system.solid_state(), system.faces(), trial.next);
  }

  StepEngine::Verdict
  StepEngine::judge(Trial &trial, double &dt, Bracket &bracket)
  {
    const std::vector<double> &h1 = s.solution.channel_half_width;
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
    // A s.held film (liquid at d/2) that this trial presses below the band
    // is a contact from the step's start on.
    pressed.clear();
    for (unsigned c = 0; c < n; ++c)
      if (is_open(c) && s.held[c] && trial.h[c] < closed * (1 - steps.closure_tolerance) &&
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
      // The bracket shrank to round-off in s.t but the margin still jumps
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
  StepEngine::closure_margin(const std::vector<double> &h) const
  {
    const std::vector<double> &h1 = s.solution.channel_half_width;
    const double upper            = closed * (1 + steps.closure_tolerance);
    const double target           = closed * (1 + 0.5 * steps.closure_tolerance);
    double F                      = std::numeric_limits<double>::infinity();
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_open(c) && !s.held[c] && h1[c] > upper)
        F = std::min(F, h[c] - target);
    return F;
  }

  void
  StepEngine::accept(const double dt, Trial &trial)
  {
    const std::vector<double> &h1 = s.solution.channel_half_width;
    const double upper            = arrival;
    // The step clipped to the end of advance_to lands there exactly.
    s.t = dt == landing_step ? landing_time : s.t + dt;
    ++s.result.n_steps;
    const double now = strain();
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (!is_open(c))
        continue;
      s.result.max_film_loss = std::max(s.result.max_film_loss, (h1[c] - trial.h[c]) / h1[c]);
      if (s.held[c])
      {
        // A s.held film (liquid while nothing presses it) that the grains
        // press at d/2 becomes a rigid contact: it cannot thin further.
        if (trial.h[c] <= h1[c] && trial.h[c] <= upper)
          trial.next.bridged[c] = 1;
        continue;
      }
      if (h1[c] <= closed * (1 + steps.closure_tolerance) || trial.h[c] > upper)
        continue;
      // Arrived at d/2: the coalescence rule (spec section 2).
      s.result.max_closure_error =
          std::max(s.result.max_closure_error, std::abs(trial.h[c] - closed) / closed);
      // Pressed to d/2, both kinds stop moving relative to each other (a
      // s.held film is a rigid contact while pressed, docs/theory.md); only
      // attractive ones are bridges.
      trial.next.bridged[c] = 1;
      if (undercooling[c] > 0)
      {
        s.held[c] = 1;
        s.result.held.emplace_back(c, now);
      }
      else
        s.result.closures.emplace_back(c, now);
    }
    state = std::move(trial.next);
    if (options.solidifying)
      solidify(dt);
  }

  void
  StepEngine::solidify(const double dt)
  {
    // The structure keeps solidifying: the triangles see the films as
    // deformed (the coalescence rule on the total half-width), new solid,
    // coalescence bridges, a fresh layout at the next solve.
    options.solidifying->advance(options.solidifying->temperature() + options.cooling_rate * dt,
                                 dt,
                                 mechanical_openings(topology, state),
                                 steps.closure_tolerance);
    system.set_solid_state(options.solidifying->solid_state());
    s.shrinkage        = options.solidifying->shrinkage_velocities();
    const double now   = strain();
    const double upper = closed * (1 + steps.closure_tolerance);
    const std::vector<double> h =
        half_widths(topology, system.solid_state(), system.faces(), state);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (s.held[c] && options.solidifying->bridged()[c])
      {
        s.held[c]        = 0; // its Delta T_b has passed: a bridge now
        state.bridged[c] = 1;
        s.result.closures.emplace_back(c, now);
        continue;
      }
      if (!is_open(c) || s.held[c])
        continue;
      if (options.solidifying->bridged()[c])
      {
        state.bridged[c] = 1;
        s.result.closures.emplace_back(c, now);
      }
      else if (h[c] <= upper)
      {
        // Closed by solidification (and deformation): a repulsive boundary
        // waiting for its undercooling, a liquid film until pressed.
        s.held[c] = 1;
        s.result.held.emplace_back(c, now);
      }
    }
  }

  double
  StepEngine::take_step(double dt)
  {
    Trial trial;
    Bracket fresh;
    fresh.F_lo      = closure_margin(s.solution.channel_half_width);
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
        solve_at(state, s.solution, s.t);
        fresh.F_lo = closure_margin(s.solution.channel_half_width);
        bracket    = fresh;
        dt         = step_bound(dt, closing_rates());
        ++s.result.n_located;
        continue;
      }
      if (verdict == Verdict::reject)
      {
        ++s.result.n_rejected;
        bracket = fresh;
      }
      else if (++s.result.n_located, ++located > max_location_trials)
        throw MechanicsError(at_step(s.result.n_steps, strain(), s.t) +
                             "a closure could not be located within the closure tolerance");
      if (dt < dt_min)
        throw MechanicsError(at_step(s.result.n_steps, strain(), s.t) +
                             "the step length underflowed: films close faster than the step "
                             "control can follow");
    }
    s.dt_next = steps.control == StepControl::adaptive
                    ? dt * std::min(2.0, 0.9 / std::sqrt(std::max(trial.error, 1e-4)))
                    : dt_max;
    accept(dt, trial);
    const std::vector<char> slid_now =
        faces_slid_past(topology, system.solid_state(), system.faces(), state);
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (slid_now[c] && !s.slid[c])
      {
        s.slid[c] = 1;
        s.result.slid_faces.emplace_back(c, strain());
      }
    const std::string too_far = slid_too_far(topology,
                                             system.solid_state(),
                                             system.faces(),
                                             state,
                                             mechanics.material.mean_grain_diameter);
    if (!too_far.empty())
      throw RunEnded{ RunStatus::neighbours_changed,
                      at_step(s.result.n_steps, strain(), s.t) + too_far };
    solve_at(state, s.solution, s.t);
    s.last_step = dt;
    return dt;
  }

  StepEngine::Undo
  StepEngine::undo_point() const
  {
    return { state,
             s.solution,
             s.t,
             s.dt_next,
             s.result.n_steps,
             s.result.closures.size(),
             s.result.held.size(),
             s.result.slid_faces.size(),
             s.result.max_film_loss,
             s.result.max_closure_error,
             s.held,
             s.slid };
  }

  void
  StepEngine::undo(const Undo &u)
  {
    state            = u.state;
    s.solution       = u.solution;
    s.t              = u.t;
    s.dt_next        = u.dt_next;
    s.result.n_steps = u.n_steps;
    s.result.closures.resize(u.n_closures);
    s.result.held.resize(u.n_held);
    s.result.slid_faces.resize(u.n_slid);
    s.result.max_film_loss     = u.max_film_loss;
    s.result.max_closure_error = u.max_closure_error;
    s.held                     = u.held;
    s.slid                     = u.slid;
  }

  StepEngine::Snapshot
  StepEngine::snapshot()
  {
    system.forget_history();
    Snapshot snap{ s, std::nullopt };
    if (options.solidifying)
      snap.solidification = *options.solidifying;
    return snap;
  }

  void
  StepEngine::restore(const Snapshot &snap)
  {
    if (snap.state.result.final_state.displacement.size() != topology.n_grains() ||
        snap.state.held.size() != topology.n_channels() ||
        snap.state.slid.size() != topology.n_channels())
      throw std::invalid_argument("StepEngine::restore: the snapshot does not belong to this RVE");
    if (options.solidifying && !snap.solidification)
      throw std::invalid_argument(
          "StepEngine::restore: the engine solidifies during the load but the snapshot holds no "
          "solidification state");
    s = snap.state; // `state` refers to s.result.final_state: still valid
    if (options.solidifying)
    {
      *options.solidifying = *snap.solidification;
      system.set_solid_state(options.solidifying->solid_state());
    }
    system.forget_history();
  }

  void
  StepEngine::end(const RunStatus status, const std::string &reason)
  {
    s.result.ended_early = true;
    s.result.status      = status;
    s.result.end_reason  = reason;
  }

  RunStatus
  StepEngine::start()
  {
    if (s.started)
      return s.result.status;
    s.started = true;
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
            s.held[c] = 1;
            s.result.held.emplace_back(c, 0.);
          }
          else
          {
            state.bridged[c] = 1;
            s.result.closures.emplace_back(c, 0.);
          }
        }
      solve_at(state, s.solution, s.t);
      nucleate(s.solution);
    }
    catch (const LockedError &e)
    {
      end(RunStatus::locked, e.what());
      return s.result.status;
    }
    catch (const RunEnded &e)
    {
      end(e.status, e.reason);
      return s.result.status;
    }
    record();
    v_pull = load.velocity_scale();
    if (v_pull > 0)
      s.initial_resistance = s.solution.dissipation / (v_pull * v_pull);
    const double rate = load.strain_rate();
    dt_max = rate > 0 ? steps.max_strain_increment / rate : std::numeric_limits<double>::infinity();
    s.dt_next = steps.control == StepControl::adaptive ? 0.1 * dt_max : dt_max;
    return s.result.status;
  }

  RunStatus
  StepEngine::advance_to(const double t_end)
  {
    if (!s.started)
      start();
    if (s.result.ended_early)
      return s.result.status;
    if (!(t_end >= s.t) || !std::isfinite(t_end))
    {
      std::ostringstream m;
      m << "StepEngine::advance_to: the end time " << t_end << " s lies before the current time "
        << s.t << " s";
      throw std::invalid_argument(m.str());
    }
    // The load may have changed since the last call (a new macro step).
    const double rate = load.strain_rate();
    dt_max = rate > 0 ? steps.max_strain_increment / rate : std::numeric_limits<double>::infinity();
    const double end_time = load.end_time();
    dt_min                = 1e-14 * (std::isfinite(end_time) ? end_time : t_end);
    v_pull                = load.velocity_scale();
    try
    {
      while (s.t < t_end * (1 - 1e-12))
      {
        if (s.result.n_steps >= steps.max_steps)
          throw RunEnded{ RunStatus::step_limit, "the step limit was reached" };
        // Cavitating runs locate the nucleation of the next pore as well:
        // a step that takes a film's pressure below its p_c by more than
        // the tolerance is undone and shortened (the pore would otherwise
        // start from an overshoot that jumps the grains' velocities).
        const bool locate_pores = options.cavitation && !options.solidifying;
        const Undo before       = locate_pores ? undo_point() : Undo();
        // The last step of this call lands on t_end exactly (accept()); the
        // step control's own proposal is kept for the next call.
        const double proposal = s.dt_next;
        landing_time          = t_end;
        landing_step          = t_end - s.t;
        double dt             = step_bound(std::min(s.dt_next, t_end - s.t), closing_rates());
        const double G_start  = locate_pores ? worst_deficit(s.solution) : 0.;
        for (unsigned located = 0;; ++located)
        {
          const double taken = take_step(dt);
          if (!locate_pores)
            break;
          const double G = worst_deficit(s.solution);
          if (G <= steps.nucleation_tolerance || located >= max_location_trials)
            break;
          undo(before);
          ++s.result.n_located;
          // Linear in the deficit from the step's start (<= 0) to here.
          dt = taken * std::clamp((0 - G_start) / (G - G_start), 1e-6, 1 - 1e-6);
        }
        if (s.t == t_end && proposal > landing_step)
          s.dt_next = std::max(s.dt_next, proposal);
        const double end_pore_supply = s.solution.pore_supply; // before this step's nucleations
        nucleate(s.solution);
        s.pore_supplied += 0.5 * s.last_step * (s.last_pore_supply + end_pore_supply);
        record();
        check_load_path();
      }
      s.t = t_end;
    }
    catch (const LockedError &e)
    {
      std::ostringstream m;
      m << e.what() << " at strain " << strain();
      end(RunStatus::locked, m.str());
    }
    catch (const RunEnded &e)
    {
      end(e.status, e.reason);
    }
    return s.result.status;
  }

  RunResult
  StepEngine::run()
  {
    const auto begin = std::chrono::steady_clock::now();
    if (start() == RunStatus::completed)
    {
      advance_to(load.end_time());
      s.result.final_solution = s.solution;
    }
    s.result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    s.result.assembly_seconds = system.assembly_seconds();
    s.result.solver           = system.solver_statistics();
    return s.result;
  }
} // namespace hottear::micro
