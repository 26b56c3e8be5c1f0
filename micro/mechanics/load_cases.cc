#include <micro/base/exceptions.h>
#include <micro/mechanics/load_cases.h>
#include <micro/tessellation/union_find.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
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

    /** Is some vertex on side @p to reached from side @p from through liquid channels and films? */
    bool
    liquid_connects(const Topology &topology,
                    const std::vector<char> &bridged,
                    const Side from,
                    const Side to)
    {
      UnionFind sets(topology.n_vertices());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!bridged[c])
          sets.unite(topology.channels[c].vertices[0], topology.channels[c].vertices[1]);
      for (const BoundaryFace &f : topology.boundary_faces)
        if (f.height > 0)
          sets.unite(f.vertices[0], f.vertices[1]);
      std::vector<char> reached(topology.n_vertices(), 0);
      for (unsigned v = 0; v < topology.n_vertices(); ++v)
        if (topology.vertices[v].sides & side_bit(from))
          reached[sets.find(v)] = 1;
      for (unsigned v = 0; v < topology.n_vertices(); ++v)
        if ((topology.vertices[v].sides & side_bit(to)) && reached[sets.find(v)])
          return true;
      return false;
    }

    std::string
    at_step(const unsigned step, const double strain)
    {
      std::ostringstream s;
      s << "step " << step << " (strain " << strain << "): ";
      return s.str();
    }

    TensionRecord
    make_record(const Topology &topology,
                const SolidState &solid,
                const SolidFaces &faces,
                const MechanicsParameters &mechanics,
                const BoundaryConditions &conditions,
                const NetworkState &state,
                const NetworkSolution &solution,
                const double time,
                const double strain_rate,
                const unsigned n_steps)
    {
      const Box &box = topology.box;
      TensionRecord r;
      r.time           = time;
      r.strain         = strain_rate * time;
      // Total stresses: the force through a side, on its grains and on the
      // liquid beside it (docs/theory.md section 7).
      const auto through = [&](const Side s)
      {
        const unsigned k = static_cast<unsigned>(s);
        return solution.side_reaction[k] + solution.side_liquid_force[k];
      };
      r.right_length          = solution.side_length[static_cast<unsigned>(Side::right)];
      r.bottom_length         = solution.side_length[static_cast<unsigned>(Side::bottom)];
      r.stress_xx             = through(Side::right) / r.right_length;
      r.stress_yy             = -through(Side::bottom) / r.bottom_length;
      r.stress_xy             = 0;
      const double P_0        = conditions[Side::top].grain_pressure;
      r.effective_stress_xx   = r.stress_xx + P_0;
      r.effective_stress_yy   = r.stress_yy + P_0;
      r.effective_stress_xy   = r.stress_xy;
      r.n_steps        = n_steps;
      r.solid_fraction        = micro::solid_fraction(topology, solid);
      const Clusters clusters = find_clusters(topology, state);

      r.n_clusters   = clusters.n_clusters();
      r.min_pressure = std::numeric_limits<double>::infinity();
      r.max_pressure = -std::numeric_limits<double>::infinity();
      for (unsigned v = 0; v < topology.n_vertices(); ++v)
        if (solution.vertex_is_liquid[v])
        {
          r.min_pressure = std::min(r.min_pressure, solution.vertex_pressure[v]);
          r.max_pressure = std::max(r.max_pressure, solution.vertex_pressure[v]);
        }
      double widest = 0;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        if (state.bridged[c])
        {
          ++r.n_bridges;
          continue;
        }
        if (is_pore(state, c))
        {
          ++r.n_pores;
          continue;
        }
        const Channel &ch = topology.channels[c];
        const double h    = solution.channel_half_width[c];
        widest            = std::max(widest, h);
        r.liquid_area += h * (faces.channel[c][0].length() + faces.channel[c][1].length());
        const double p = 0.5 * (solution.vertex_pressure[ch.vertices[0]] +
                                solution.vertex_pressure[ch.vertices[1]]);
        if (p < cavitation_pressure(mechanics, h))
          ++r.n_cavitating;
      }
      if (r.min_pressure > r.max_pressure)
        r.min_pressure = r.max_pressure = 0;
      r.widest_cavitation_pressure = widest > 0 ? cavitation_pressure(mechanics, widest) : 0;
      r.dissipation                = solution.dissipation;
      for (const double q : solution.vertex_supply)
        r.feeding_rate += q;
      r.backward_error  = solution.backward_error;
      r.mass_imbalance  = solution.mass_imbalance;
      r.force_imbalance = solution.force_imbalance;
      return r;
    }
  } // namespace

  BoundaryConditions
  tension_conditions(const Box &box, const TensionParameters &p)
  {
    BoundaryConditions c;
    c[Side::left].fix_velocity   = true;
    c[Side::left].velocity       = 0;
    c[Side::bottom].fix_velocity = true;
    c[Side::bottom].velocity     = 0;
    c[Side::right].fix_velocity  = true;
    c[Side::right].velocity      = p.strain_rate * box.width;
    c[Side::top].grain_pressure  = p.pressure;
    c[Side::top].fix_pressure    = p.ideal_feeding;
    c[Side::top].pressure        = p.pressure;
    c.reference_pressure         = p.pressure;
    return c;
  }

  TensionResult
  run_tension_test(const Topology &topology,
                   const SolidState &solid,
                   const MechanicsParameters &mechanics,
                   const TensionParameters &tension,
                   const StepParameters &steps,
                   const NetworkState &initial,
                   const std::function<void(const TensionRecord &)> &on_step,
                   RveSolidification *solidifying,
                   const double cooling_rate)
  {
    const auto start = std::chrono::steady_clock::now();
    if (topology.boundary != BoundaryKind::box)
      throw InputError("the tension test needs a box RVE (Microstructure/Boundary = box)");
    if (!(tension.strain_rate > 0) || !(tension.final_strain > 0))
      throw InputError("the tension test needs a positive strain rate and final strain");
    if (steps.control == StepControl::adaptive && steps.scheme != TimeScheme::heun)
      throw InputError("the adaptive step control estimates its error with Heun's scheme: "
                       "set the time scheme to heun");

    const BoundaryConditions conditions = tension_conditions(topology.box, tension);
    const double t_final                = tension.final_strain / tension.strain_rate;
    const double dt_max                 = steps.max_strain_increment / tension.strain_rate;
    const double closed                 = 0.5 * mechanics.coalescence_distance;
    const double f                      = steps.closure_fraction;

    if (solidifying && !(cooling_rate < 0))
      throw InputError(
          "a tension test that solidifies during the load needs a cooling rate < 0 K/s");
    NetworkSystem system(topology, solidifying ? solidifying->solid_state() : solid, mechanics);
    std::vector<double> shrinkage;
    TensionResult result;
    result.final_state  = initial;
    NetworkState &state = result.final_state;
    double t            = 0;

    const auto finish = [&]()
    {
      result.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      result.assembly_seconds = system.assembly_seconds();
      result.solver           = system.solver_statistics();
      return result;
    };
    // Solutions are solved into (their storage reused: no page faults per step).
    const auto solve_at = [&](const NetworkState &s, NetworkSolution &into)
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
    };

    // Pore nucleation after a solve: the channel furthest below its
    // cavitation pressure becomes a pore, then solve again, until none is.
    const auto nucleate = [&](NetworkSolution &s)
    {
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
    };
    // Gas area of the pores: their channels plus the liquid they supplied.
    double pore_supplied = 0, last_pore_supply = 0;
    const auto pore_area = [&](const NetworkSolution &s)
    {
      double area = pore_supplied;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (is_pore(state, c))
          area += s.channel_half_width[c] *
                  (system.faces().channel[c][0].length() + system.faces().channel[c][1].length());
      return area;
    };

    NetworkSolution solution, second;
    try
    {
      solve_at(state, solution);
      nucleate(solution);
    }
    catch (const LockedError &e)
    {
      result.ended_early = true;
      result.end_reason  = e.what();
      return finish();
    }
    // One row of the history (and the observers) after the solve of the current state.
    const auto record = [&]()
    {
      result.history.push_back(make_record(topology,
                                           system.solid_state(),
                                           system.faces(),
                                           mechanics,
                                           conditions,
                                           state,
                                           solution,
                                           t,
                                           tension.strain_rate,
                                           result.n_steps));
      TensionRecord &r = result.history.back();
      r.pore_area      = pore_area(solution);
      last_pore_supply = solution.pore_supply;
      if (solidifying)
        r.temperature = solidifying->temperature();
      if (on_step)
        on_step(r);
      if (tension.observer)
        tension.observer({ result.n_steps, r.strain, state, solution, system.solid_state(), r });
    };
    record();

    double dt_next = steps.control == StepControl::adaptive ? 0.1 * dt_max : dt_max;
    while (t < t_final * (1 - 1e-12))
    {
      if (result.n_steps >= steps.max_steps)
      {
        result.ended_early = true;
        result.end_reason  = "the step limit was reached";
        break;
      }
      std::vector<double> rate1 = closure_rates(topology, solution);
      if (solidifying)
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          rate1[c] -=
              shrinkage.empty()
                  ? 0.
                  : shrinkage[c] / std::max(solidifying->parameters().alloy.shrinkage, 1e-300);
      const std::vector<double> &h1 = solution.channel_half_width;

      // Step length: control, closure guard, events.
      double dt = std::min(dt_next, t_final - t);
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!state.bridged[c] && rate1[c] < 0)
        {
          const double to_closure = h1[c] - closed;
          double limit            = to_closure / -rate1[c];
          if (steps.control != StepControl::fixed && to_closure > f * h1[c])
            limit = f * h1[c] / -rate1[c];
          dt = std::min(dt, limit);
        }

      NetworkState next = state;
      std::vector<double> rate2;
      bool accepted = true;
      double error  = 0;
      if (steps.scheme == TimeScheme::forward_euler)
        for (unsigned g = 0; g < topology.n_grains(); ++g)
          next.displacement[g] += dt * solution.grain_velocity[g];
      else
      {
        NetworkState predictor = state;
        for (unsigned g = 0; g < topology.n_grains(); ++g)
          predictor.displacement[g] += dt * solution.grain_velocity[g];
        try
        {
          solve_at(predictor, second);
        }
        catch (const LockedError &e)
        {
          result.ended_early = true;
          result.end_reason  = e.what();
          break;
        }
        for (unsigned g = 0; g < topology.n_grains(); ++g)
          next.displacement[g] +=
              0.5 * dt * (solution.grain_velocity[g] + second.grain_velocity[g]);
        rate2 = closure_rates(topology, second);
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (!state.bridged[c])
            error = std::max(error,
                             0.5 * dt * std::abs(rate2[c] - rate1[c]) / (steps.tolerance * h1[c]));
        if (steps.control == StepControl::adaptive && error > 1)
          accepted = false;
      }

      // New half-widths: closures become bridges, interpenetration is rejected.
      std::vector<unsigned> closing;
      for (unsigned c = 0; c < topology.n_channels() && accepted; ++c)
        if (!state.bridged[c])
        {
          const double h =
              channel_geometry(topology, system.solid_state(), system.faces(), next, c).h;
          if (h <= 0)
            accepted = false;
          else if (h <= closed * (1 + 1e-9))
            closing.push_back(c);
        }
      if (!accepted)
      {
        ++result.n_rejected;
        dt_next = steps.control == StepControl::adaptive
                      ? dt * std::max(0.2, 0.9 / std::sqrt(error))
                      : 0.5 * dt;
        if (dt_next < 1e-14 * t_final)
          throw MechanicsError(
              at_step(result.n_steps, tension.strain_rate * t) +
              "the step length underflowed: films close faster than the step control can follow");
        continue;
      }

      t += dt;
      ++result.n_steps;
      for (const unsigned c : closing)
      {
        next.bridged[c] = 1;
        result.closures.emplace_back(c, tension.strain_rate * t);
      }
      state = next;
      if (solidifying)
      {
        // The structure keeps solidifying: new solid, coalescence bridges,
        // films closed by solidification and deformation together.
        solidifying->advance(solidifying->temperature() + cooling_rate * dt, dt);
        system.set_solid_state(solidifying->solid_state());
        shrinkage = solidifying->shrinkage_velocities();
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (!state.bridged[c] &&
              (solidifying->bridged()[c] ||
               channel_geometry(topology, system.solid_state(), system.faces(), state, c).h <=
                   closed * (1 + 1e-9)))
          {
            state.bridged[c] = 1;
            result.closures.emplace_back(c, tension.strain_rate * t);
          }
      }
      if (steps.control == StepControl::adaptive)
        dt_next = dt * std::min(2.0, 0.9 / std::sqrt(std::max(error, 1e-4)));
      else
        dt_next = dt_max;

      // Faces that no longer face each other mean the channel list is out of date.
      for (unsigned c = 0; c < topology.n_channels() && !result.ended_early; ++c)
        if (!state.bridged[c])
        {
          const ChannelGeometry g =
              channel_geometry(topology, system.solid_state(), system.faces(), state, c);
          const double slip = std::abs(g.relative_displacement.dot(topology.channels[c].tangent));
          if (slip > std::max(g.overlap.L, 0.25 * mechanics.material.mean_grain_diameter))
          {
            std::ostringstream m;
            m << "grains " << topology.channels[c].grains[0] << " and "
              << topology.channels[c].grains[1] << " have slid past each other at strain "
              << tension.strain_rate * t << " (tangential displacement " << slip
              << " m, face length " << g.overlap.L
              << " m, a quarter grain diameter): the neighbours have changed";
            result.ended_early = true;
            result.end_reason  = m.str();
          }
        }
      if (result.ended_early)
        break;
      double end_pore_supply = 0; // before this step's nucleations: the step's pores
      try
      {
        solve_at(state, solution);
        end_pore_supply = solution.pore_supply;
        nucleate(solution);
      }
      catch (const LockedError &e)
      {
        std::ostringstream m;
        m << e.what() << " at strain " << tension.strain_rate * t;
        result.ended_early = true;
        result.end_reason  = m.str();
        break;
      }
      pore_supplied += 0.5 * dt * (last_pore_supply + end_pore_supply);
      record();
    }
    result.final_solution = solution;
    return finish();
  }

  PermeabilityResult
  compute_permeability(const Topology &topology,
                       const SolidState &solid,
                       const MechanicsParameters &mechanics,
                       const double pressure_drop,
                       const std::array<bool, 2> &directions,
                       const std::vector<char> &bridged)
  {
    if (!(pressure_drop > 0))
      throw InputError("the permeability needs a positive pressure drop");
    NetworkSystem system(topology, solid, mechanics);
    NetworkState state = reference_state(topology);
    if (!bridged.empty())
    {
      if (bridged.size() != topology.n_channels())
        throw std::invalid_argument("compute_permeability: one bridged flag per channel expected");
      state.bridged = bridged;
    }
    const Box &box  = topology.box;
    const double mu = mechanics.material.viscosity;
    PermeabilityResult result;
    for (unsigned d = 0; d < 2; ++d)
    {
      if (!directions[d])
        continue;
      const double length = d == 0 ? box.width : box.height;
      BoundaryConditions conditions;
      conditions.fix_all_grains = true;
      if (topology.boundary == BoundaryKind::periodic)
        conditions.pressure_gradient[d] = -pressure_drop / length;
      else
      {
        const Side inlet                = d == 0 ? Side::left : Side::bottom,
                   outlet               = d == 0 ? Side::right : Side::top;
        conditions[inlet].fix_pressure  = true;
        conditions[inlet].pressure      = pressure_drop;
        conditions[outlet].fix_pressure = true;
        conditions[outlet].pressure     = 0;
      }
      // A box RVE whose liquid no longer connects the inlet to the outlet
      // side has K = 0 exactly (the solve would return round-off).
      if (topology.boundary != BoundaryKind::periodic &&
          !liquid_connects(topology,
                           state.bridged,
                           d == 0 ? Side::left : Side::bottom,
                           d == 0 ? Side::right : Side::top))
        continue;
      const NetworkSolution s = system.solve(state, conditions);
      Point mean_flux         = Point::Zero();
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        const double q    = 0.5 * (s.channel_flux[c][0] - s.channel_flux[c][1]); // from i to j
        mean_flux += q * (ch.end_points[1] - ch.end_points[0]);
      }
      for (unsigned f = 0; f < topology.n_boundary_faces(); ++f)
      {
        const BoundaryFace &face = topology.boundary_faces[f];
        mean_flux += s.face_flux[f] * (topology.vertices[face.vertices[1]].position -
                                       topology.vertices[face.vertices[0]].position);
      }
      mean_flux /= box.area();
      result.K.col(d) = mu * mean_flux * length / pressure_drop;
      if (topology.boundary != BoundaryKind::periodic)
      {
        double inflow = 0;
        for (unsigned v = 0; v < topology.n_vertices(); ++v)
          if (topology.vertices[v].sides & side_bit(d == 0 ? Side::left : Side::bottom))
            inflow += s.vertex_supply[v];
        const double width             = d == 0 ? box.height : box.width;
        result.K_from_boundary_flux[d] = mu * inflow * length / (pressure_drop * width);
      }
      result.mass_imbalance   = std::max(result.mass_imbalance, s.mass_imbalance);
      result.backward_error   = std::max(result.backward_error, s.backward_error);
      result.n_sealed_pockets = std::max(result.n_sealed_pockets, s.n_sealed_pockets);
    }
    return result;
  }

  double
  hexagonal_permeability(const double spacing, const double g)
  {
    const double r = std::sqrt(g);
    return spacing * spacing / 12 * (1 - r) * (1 - r) * (1 - r) / r;
  }
} // namespace hottear::micro
