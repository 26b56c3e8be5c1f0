#include <micro/base/exceptions.h>
#include <micro/mechanics/load_cases.h>
#include <micro/mechanics/tension_run.h>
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

    if (solidifying && !(cooling_rate < 0))
      throw InputError(
          "a tension test that solidifies during the load needs a cooling rate < 0 K/s");
    if (!(steps.closure_tolerance > 0 && steps.closure_tolerance < 1e-3))
      throw InputError("the closure tolerance must lie in (0, 1e-3)");

    const BoundaryConditions conditions = tension_conditions(topology.box, tension);
    const auto record = [&](const NetworkSystem &system,
                            const NetworkState &state,
                            const NetworkSolution &solution,
                            const double time,
                            const unsigned n_steps)
    {
      return make_record(topology,
                         system.solid_state(),
                         system.faces(),
                         mechanics,
                         conditions,
                         state,
                         solution,
                         time,
                         tension.strain_rate,
                         n_steps);
    };
    TensionRun run(topology,
                   solid,
                   mechanics,
                   tension,
                   steps,
                   initial,
                   conditions,
                   on_step,
                   solidifying,
                   cooling_rate,
                   record);
    TensionResult result = run.run();
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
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
