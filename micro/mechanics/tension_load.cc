#include <micro/mechanics/tension_load.h>

#include <algorithm>
#include <limits>

namespace hottear::micro
{
  namespace
  {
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
      TensionRecord r;
      r.time   = time;
      r.strain = strain_rate * time;
      // Total stresses: the force through a side, on its grains and on the
      // liquid beside it (docs/theory.md section 7).
      const auto through = [&](const Side s)
      {
        const unsigned k = static_cast<unsigned>(s);
        return solution.side_reaction[k] + solution.side_liquid_force[k];
      };
      r.right_length   = solution.side_length[static_cast<unsigned>(Side::right)];
      r.bottom_length  = solution.side_length[static_cast<unsigned>(Side::bottom)];
      const double P_0 = conditions[Side::top].grain_pressure;
      // Per the RVE's size (the box's height and width), so that mirroring
      // the RVE changes nothing: what the skeleton carries beyond P_0 (the
      // side's force less the uniform -P_0 l it puts on the length l a
      // pressure acts on) per box length, then sigma = sigma' - P_0 I
      // exactly (issue 12 item j; it was the force per l: l_right and the
      // mirrored l_left differ).
      r.effective_stress_xx = (through(Side::right) + P_0 * r.right_length) / topology.box.height;
      r.effective_stress_yy = -(through(Side::bottom) - P_0 * r.bottom_length) / topology.box.width;
      r.effective_stress_xy = 0;
      r.stress_xx           = r.effective_stress_xx - P_0;
      r.stress_yy           = r.effective_stress_yy - P_0;
      r.stress_xy           = 0;
      r.n_steps             = n_steps;
      r.solid_fraction      = micro::solid_fraction(topology, solid);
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

  TensionLoad::TensionLoad(const Topology &topology,
                           const MechanicsParameters &mechanics,
                           const TensionParameters &tension)
      : topology(topology), mechanics(mechanics), tension(tension),
        conditions_(tension_conditions(topology.box, tension))
  {
  }

  const BoundaryConditions &
  TensionLoad::conditions(double) const
  {
    return conditions_;
  }

  double
  TensionLoad::velocity_scale() const
  {
    return tension.strain_rate * topology.box.width;
  }

  double
  TensionLoad::strain_rate() const
  {
    return tension.strain_rate;
  }

  double
  TensionLoad::strain(const double t) const
  {
    return tension.strain_rate * t;
  }

  double
  TensionLoad::end_time() const
  {
    return tension.final_strain / tension.strain_rate;
  }

  std::vector<std::array<Side, 2>>
  TensionLoad::tear_sides() const
  {
    return { { Side::bottom, Side::top } };
  }

  StepRecord
  TensionLoad::record(const NetworkSystem &system,
                      const NetworkState &state,
                      const NetworkSolution &solution,
                      const double t,
                      const unsigned n_steps) const
  {
    return make_record(topology,
                       system.solid_state(),
                       system.faces(),
                       mechanics,
                       conditions_,
                       state,
                       solution,
                       t,
                       tension.strain_rate,
                       n_steps);
  }
} // namespace hottear::micro
