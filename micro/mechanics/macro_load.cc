#include <micro/mechanics/macro_load.h>

#include <micro/mechanics/step_record.h>
#include <micro/solid/solid_state.h>

#include <cmath>
#include <stdexcept>

namespace hottear::micro
{
  Eigen::Matrix2d
  strain_rate_tensor(const std::array<double, 3> &c)
  {
    Eigen::Matrix2d D;
    D << c[0], c[2], c[2], c[1];
    return D;
  }

  Eigen::Matrix2d
  deviatoric(const Eigen::Matrix2d &D)
  {
    return D - 0.5 * D.trace() * Eigen::Matrix2d::Identity();
  }

  BoundaryConditions
  macro_conditions(const Eigen::Matrix2d &D,
                   const double P,
                   const MacroFeeding feeding,
                   const SupplyRule supply)
  {
    BoundaryConditions c;
    c.macro.active      = true;
    const Eigen::Matrix2d symmetric = 0.5 * (D + D.transpose());
    c.macro.strain_rate = feeding == MacroFeeding::undrained ? deviatoric(symmetric) : symmetric;
    c.macro.pressure    = P;
    c.macro.feeding     = feeding;
    c.macro.supply      = supply;
    c.reference_pressure = P;
    return c;
  }

  Eigen::Matrix2d
  periodic_permeability(NetworkSystem &system, const NetworkState &state, const double viscosity)
  {
    const Topology &topology = system.topology();
    if (topology.boundary != BoundaryKind::periodic)
      throw std::invalid_argument("periodic_permeability: needs a periodic RVE");
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + state.displacement_gradient;
    const double area       = deformed_area(topology.box, state.displacement_gradient);
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
    for (unsigned d = 0; d < 2; ++d)
    {
      BoundaryConditions conditions;
      conditions.fix_all_grains       = true;
      conditions.pressure_gradient[d] = -1.0; // Pa/m
      const NetworkSolution s         = system.solve(state, conditions);
      Point mean_flux                 = Point::Zero();
      for (unsigned c = 0; c < topology.n_channels(); ++c)
      {
        const Channel &ch = topology.channels[c];
        const double q    = 0.5 * (s.channel_flux[c][0] - s.channel_flux[c][1]); // from i to j
        mean_flux += q * (F * (ch.end_points[1] - ch.end_points[0]));
      }
      K.col(d) = viscosity * mean_flux / area; // K = mu q / |grad p|
    }
    return K;
  }

  MacroLoadCase::MacroLoadCase(const Topology &topology,
                               const MechanicsParameters &mechanics,
                               const MacroFeeding feeding,
                               const SupplyRule supply,
                               const double final_strain)
      : topology(topology), mechanics(mechanics), feeding(feeding), supply(supply),
        final_strain(final_strain),
        conditions_(macro_conditions(Eigen::Matrix2d::Zero(), 0, feeding, supply))
  {
    if (topology.boundary != BoundaryKind::periodic)
      throw std::invalid_argument("MacroLoadCase: a macroscopic load needs a periodic RVE");
  }

  void
  MacroLoadCase::set_input(const Eigen::Matrix2d &D, const double P, const double t)
  {
    resume(D, P, t, strain(t));
  }

  void
  MacroLoadCase::resume(const Eigen::Matrix2d &D, const double P, const double t, const double strain_at_t)
  {
    strain_begin = strain_at_t;
    t_begin      = t;
    input_D      = D;
    conditions_  = macro_conditions(D, P, feeding, supply);
  }

  const BoundaryConditions &
  MacroLoadCase::conditions(double) const
  {
    return conditions_;
  }

  double
  MacroLoadCase::velocity_scale() const
  {
    return strain_rate() * topology.box.width;
  }

  double
  MacroLoadCase::strain_rate() const
  {
    return conditions_.macro.strain_rate.norm();
  }

  double
  MacroLoadCase::strain(const double t) const
  {
    return strain_begin + strain_rate() * (t - t_begin);
  }

  double
  MacroLoadCase::end_time() const
  {
    const double rate = strain_rate();
    if (!std::isfinite(final_strain) || !(rate > 0))
      return std::numeric_limits<double>::infinity();
    return t_begin + (final_strain - strain_begin) / rate;
  }

  StepRecord
  MacroLoadCase::record(const NetworkSystem &system,
                        const NetworkState &state,
                        const NetworkSolution &solution,
                        const double t,
                        const unsigned n_steps) const
  {
    StepRecord r;
    r.time                  = t;
    r.strain                = strain(t);
    const MacroAverages &a  = solution.macro;
    r.stress_xx             = a.stress(0, 0);
    r.stress_yy             = a.stress(1, 1);
    r.stress_xy             = a.stress(0, 1);
    r.effective_stress_xx   = a.effective_stress(0, 0);
    r.effective_stress_yy   = a.effective_stress(1, 1);
    r.effective_stress_xy   = a.effective_stress(0, 1);
    r.n_steps               = n_steps;
    r.solid_fraction        = micro::solid_fraction(topology, system.solid_state());
    r.n_clusters            = find_clusters(topology, state).n_clusters();
    r.min_pressure          = std::numeric_limits<double>::infinity();
    r.max_pressure          = -std::numeric_limits<double>::infinity();
    for (unsigned v = 0; v < topology.n_vertices(); ++v)
      if (solution.vertex_is_liquid[v])
      {
        r.min_pressure = std::min(r.min_pressure, solution.vertex_pressure[v]);
        r.max_pressure = std::max(r.max_pressure, solution.vertex_pressure[v]);
      }
    if (r.min_pressure > r.max_pressure)
      r.min_pressure = r.max_pressure = 0;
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
      r.liquid_area += h * (system.faces().channel[c][0].length() + system.faces().channel[c][1].length());
      const double p = 0.5 * (solution.vertex_pressure[ch.vertices[0]] +
                              solution.vertex_pressure[ch.vertices[1]]);
      if (p < cavitation_pressure(mechanics, h))
        ++r.n_cavitating;
    }
    r.widest_cavitation_pressure = widest > 0 ? cavitation_pressure(mechanics, widest) : 0;
    r.dissipation                = solution.dissipation;
    r.feeding_rate               = a.liquid_supply;
    r.backward_error             = solution.backward_error;
    r.mass_imbalance             = solution.mass_imbalance;
    r.force_imbalance            = solution.force_imbalance;
    return r;
  }
} // namespace hottear::micro
