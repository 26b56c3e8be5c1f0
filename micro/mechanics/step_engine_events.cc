// The stepping engine's events after a step: pore nucleation, the gas area
// of the pores, tearing and jamming (docs/theory.md section 7).

#include <micro/base/exceptions.h>
#include <micro/mechanics/step_engine.h>
#include <micro/mechanics/step_engine_detail.h>
#include <micro/tessellation/union_find.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hottear::micro
{
  using step_engine_detail::RunEnded;

  void
  StepEngine::nucleate(NetworkSolution &solved)
  {
    // The channel furthest below its cavitation pressure becomes a pore,
    // then the state is solved again, until none is.
    if (!options.cavitation)
      return;
    for (unsigned round = 0; round < topology.n_channels(); ++round)
    {
      double worst   = 0;
      unsigned which = invalid_index;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!state.bridged[c] && !is_pore(state, c))
        {
          const Channel &ch    = topology.channels[c];
          const double p       = 0.5 * (solved.vertex_pressure[ch.vertices[0]] +
                                  solved.vertex_pressure[ch.vertices[1]]);
          const double deficit = cavitation_pressure(mechanics, solved.channel_half_width[c]) - p;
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
      state.pore_pressure[which] = cavitation_pressure(mechanics, solved.channel_half_width[which]);
      s.result.pores.emplace_back(which, strain());
      solve_at(state, solved, s.t);
    }
  }

  double
  StepEngine::pore_area(const NetworkSolution &solved) const
  {
    double area = s.pore_supplied;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (is_pore(state, c))
        area += solved.channel_half_width[c] *
                (system.faces().channel[c][0].length() + system.faces().channel[c][1].length());
    return area;
  }

  void
  StepEngine::check_load_path()
  {
    // Tearing: a connected path of pores from one side to the other cuts
    // the load path (docs/theory.md). Topological, so no frame (a uniform
    // velocity) and no step length changes the verdict; the record of this
    // moment is kept, the run stops.
    if (!state.pore.empty())
      for (const std::array<Side, 2> &sides : load.tear_sides())
      {
        UnionFind sets(topology.n_vertices());
        unsigned n_pores = 0;
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (is_pore(state, c))
          {
            sets.unite(topology.channels[c].vertices[0], topology.channels[c].vertices[1]);
            ++n_pores;
          }
        std::vector<char> reached(topology.n_vertices(), 0);
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (is_pore(state, c))
            for (const unsigned v : topology.channels[c].vertices)
              if (topology.vertices[v].sides & side_bit(sides[0]))
                reached[sets.find(v)] = 1;
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (is_pore(state, c))
            for (const unsigned v : topology.channels[c].vertices)
              if ((topology.vertices[v].sides & side_bit(sides[1])) && reached[sets.find(v)])
              {
                std::ostringstream m;
                m << "the RVE has torn at strain " << strain() << ": pores link the "
                  << side_name(sides[0]) << " and the " << side_name(sides[1]) << " side ("
                  << n_pores << " pores; the load path is cut)";
                s.result.torn_strain = strain();
                throw RunEnded{ RunStatus::torn, m.str() };
              }
      }
    // Jamming: the resistance (frame-invariant: the dissipation) diverges
    // as films between grains that span the RVE are squeezed to d/2.
    if (steps.lock_resistance_ratio > 0 && v_pull > 0 && s.initial_resistance > 0)
    {
      const double ratio = s.solution.dissipation / (v_pull * v_pull) / s.initial_resistance;
      if (ratio > steps.lock_resistance_ratio)
      {
        std::ostringstream m;
        m << "the RVE has jammed at strain " << strain()
          << ": its resistance (dissipation / V^2) is " << ratio
          << " times its initial value, beyond " << steps.lock_resistance_ratio
          << " (films between grains that span the RVE squeezed to d/2: the rigid grains would "
             "have to deform)";
        throw RunEnded{ RunStatus::locked, m.str() };
      }
    }
    // Runaway: grains far faster than the load relative to a neighbour
    // across a liquid film, once pores let them go (relative, so
    // frame-invariant). Without pores the liquid network is intact, and
    // fast relative motion is the squeeze of films near d/2 (a jam, above).
    const bool has_pores =
        std::find(state.pore.begin(), state.pore.end(), char(1)) != state.pore.end();
    if (!(steps.tear_velocity_ratio > 0) || !(v_pull > 0) || !has_pores)
      return;
    double fastest = 0;
    unsigned which = invalid_index;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!state.bridged[c])
      {
        const Channel &ch = topology.channels[c];
        const double moving =
            (s.solution.grain_velocity[ch.grains[1]] - s.solution.grain_velocity[ch.grains[0]])
                .norm();
        if (moving > fastest)
        {
          fastest = moving;
          which   = c;
        }
      }
    if (fastest > steps.tear_velocity_ratio * v_pull)
    {
      const Channel &ch = topology.channels[which];
      std::ostringstream m;
      m << "the RVE has torn at strain " << strain() << ": grains " << ch.grains[0] << " and "
        << ch.grains[1] << " move apart at " << fastest << " m/s across channel " << which << ", "
        << fastest / v_pull
        << " times the load's velocity (the load path no longer resists the imposed motion)";
      s.result.torn_strain = strain();
      throw RunEnded{ RunStatus::torn, m.str() };
    }
  }

  double
  StepEngine::worst_deficit(const NetworkSolution &solved) const
  {
    double worst = -std::numeric_limits<double>::infinity();
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      if (!state.bridged[c] && !is_pore(state, c))
      {
        const Channel &ch = topology.channels[c];
        const double p_c  = cavitation_pressure(mechanics, solved.channel_half_width[c]);
        const double p =
            0.5 * (solved.vertex_pressure[ch.vertices[0]] + solved.vertex_pressure[ch.vertices[1]]);
        worst = std::max(worst, (p_c - p) / std::abs(p_c));
      }
    return worst;
  }

} // namespace hottear::micro
