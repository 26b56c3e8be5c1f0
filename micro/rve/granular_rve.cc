#include <micro/base/binary_io.h>
#include <micro/base/exceptions.h>
#include <micro/mechanics/tension_stepping.h>
#include <micro/rve/granular_rve.h>
#include <micro/tessellation/tessellation.h>

#include <cmath>
#include <limits>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>

#ifndef HOTTEAR_VERSION
#  define HOTTEAR_VERSION "unknown"
#endif

namespace hottear::micro
{
  namespace
  {
    constexpr char state_magic[9] = "HTRVEST1";

    /** The parameters a state file must have been written with, by name. */
    std::vector<std::pair<const char *, double>>
    fingerprint(const GranularRveParameters &p)
    {
      return { { "n_grains", double(p.nuclei.n_grains) },
               { "seed", double(p.nuclei.seed) },
               { "mean grain diameter", p.nuclei.mean_grain_diameter },
               { "minimum separation", p.nuclei.minimum_separation },
               { "solidify", double(p.solidify) },
               { "solid fraction", p.solidify ? 0. : p.solid_fraction },
               { "initial temperature", p.solidify && !(p.target_solid_fraction > 0) ? p.initial_temperature : 0. },
               { "target solid fraction", p.solidify ? p.target_solid_fraction : 0. },
               { "cooling rate", p.solidify ? p.cooling_rate : 0. },
               { "solidify during load", double(p.solidify_during_load) },
               { "viscosity", p.mechanics.material.viscosity },
               { "coalescence distance", p.mechanics.coalescence_distance },
               { "impregnation factor", p.mechanics.impregnation_factor },
               { "feeding", double(p.feeding) },
               { "supply rule", double(p.supply) },
               { "max strain increment", p.max_strain_increment },
               { "closure fraction", p.closure_fraction } };
    }

    void
    check_parameters(const GranularRveParameters &p)
    {
      const auto require = [](const bool ok, const std::string &message)
      {
        if (!ok)
          throw InputError(message);
      };
      require(p.max_strain_increment > 0, "the RVE's max strain increment must be positive");
      require(p.closure_fraction > 0 && p.closure_fraction < 1,
              "the RVE's closure fraction must lie in (0, 1)");
      require(p.solidify || (p.solid_fraction > 0 && p.solid_fraction < 1),
              "the RVE's solid fraction must lie in (0, 1)");
      require(!p.solidify || p.cooling_rate < 0, "the RVE's cooling rate must be negative");
      require(!p.solidify_during_load || p.solidify,
              "Solidify during load needs an RVE solidified from the liquid (solidify = true)");
    }
  } // namespace

  /** Everything advance() changes: restore() and save() work on this. */
  struct RveMutableState
  {
    NetworkState network;
    std::optional<RveSolidification> solidification;
    double time         = 0;
    unsigned n_steps    = 0;
    double last_step    = 0;
  };

  struct GranularRve::Impl
  {
    GranularRveParameters parameters;
    Nuclei nuclei;
    Topology topology;
    SolidState frozen_solid;
    RveMutableState now, before;
    std::unique_ptr<NetworkSystem> system, fixed;
    NetworkSolution solution;

    const SolidState &
    solid() const
    {
      return now.solidification ? now.solidification->solid_state() : frozen_solid;
    }

    /** New network systems for the current solid (after load or solidification). */
    void
    rebuild_systems()
    {
      system = std::make_unique<NetworkSystem>(topology, solid(), parameters.mechanics);
      fixed  = std::make_unique<NetworkSystem>(topology, solid(), parameters.mechanics);
    }

    MacroOutput
    advance(const MacroInput &input, double dt);
    /** Fills the averages of @p out at the current state (one solve, tangent, permeability). */
    void
    report(const BoundaryConditions &conditions, MacroOutput &out);
  };

  GranularRve::GranularRve(const GranularRveParameters &parameters) : impl(std::make_unique<Impl>())
  {
    check_parameters(parameters);
    Impl &m      = *impl;
    m.parameters = parameters;
    m.nuclei     = generate_random_nuclei(parameters.nuclei);
    m.topology   = tessellate(m.nuclei, BoundaryKind::periodic);
    m.now.network = reference_state(m.topology);
    if (parameters.solidify)
    {
      m.now.solidification.emplace(m.topology, parameters.solidification);
      RveSolidification &rve = *m.now.solidification;
      const double step      = std::abs(parameters.temperature_step);
      if (parameters.target_solid_fraction > 0)
      {
        CoolingParameters cooling;
        cooling.cooling_rate          = parameters.cooling_rate;
        cooling.target_solid_fraction = parameters.target_solid_fraction;
        cooling.temperature_step      = step;
        cooling.feeding_sides         = 0;
        cool_to_solid_fraction(rve, cooling);
      }
      else
        while (rve.temperature() > parameters.initial_temperature)
        {
          const double T = std::max(parameters.initial_temperature, rve.temperature() - step);
          rve.advance(T, (rve.temperature() - T) / -parameters.cooling_rate);
        }
      m.now.network.bridged = rve.bridged();
    }
    else
      m.frozen_solid = uniform_solid_state(m.topology, parameters.solid_fraction);
    m.rebuild_systems();
    m.before = m.now;
  }

  GranularRve::~GranularRve() = default;

  const NetworkState &
  GranularRve::state() const
  {
    return impl->now.network;
  }
  const Topology &
  GranularRve::topology() const
  {
    return impl->topology;
  }
  const SolidState &
  GranularRve::solid_state() const
  {
    return impl->solid();
  }
  double
  GranularRve::temperature() const
  {
    return impl->now.solidification ? impl->now.solidification->temperature()
                                    : std::numeric_limits<double>::quiet_NaN();
  }
  double
  GranularRve::time() const
  {
    return impl->now.time;
  }
  unsigned
  GranularRve::n_steps() const
  {
    return impl->now.n_steps;
  }

  MacroOutput
  GranularRve::advance(const MacroInput &input, const double dt)
  {
    if (!(dt > 0) || !std::isfinite(dt))
      throw std::invalid_argument("GranularRve::advance: the step must be positive and finite");
    impl->before = impl->now;
    return impl->advance(input, dt);
  }

  void
  GranularRve::restore()
  {
    impl->now = impl->before;
    impl->system->set_solid_state(impl->solid());
    impl->fixed->set_solid_state(impl->solid());
  }

  MacroOutput
  GranularRve::Impl::advance(const MacroInput &input, const double dt)
  {
    MacroOutput out;
    const Eigen::Matrix2d D = strain_rate_tensor(input.strain_rate);
    const BoundaryConditions conditions =
        macro_conditions(D, input.liquid_pressure, parameters.feeding, parameters.supply);
    const Eigen::Matrix2d &L = conditions.macro.strain_rate;
    const double rate        = L.norm(); // Frobenius
    const double d_half      = 0.5 * parameters.mechanics.coalescence_distance;
    const bool solidifying   = parameters.solidify_during_load && now.solidification;
    const double t_start     = now.time;
    double t                 = 0;
    unsigned n_steps         = 0;
    std::vector<double> shrinkage;
    const auto where = [&]()
    {
      std::ostringstream s;
      s << "micro step " << now.n_steps + 1 << " at t = " << now.time << " s";
      return s.str();
    };
    try
    {
      while (t < dt * (1 - 1e-12))
      {
        if (solidifying)
          shrinkage = now.solidification->shrinkage_velocities();
        system->solve(now.network, conditions, shrinkage, solution);
        const std::string unbalanced = balance_failure(solution, parameters.balance_tolerance);
        if (!unbalanced.empty())
        {
          out.status = MicroStatus::failed;
          out.reason = where() + ": " + unbalanced;
          return out;
        }
        // Step: the strain increment, the closure bound, and closure events.
        double step = dt - t;
        if (rate > 0)
          step = std::min(step, parameters.max_strain_increment / rate);
        const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + now.network.displacement_gradient;
        std::vector<char> closing(topology.n_channels(), 0);
        for (unsigned c = 0; c < topology.n_channels(); ++c)
        {
          if (now.network.bridged[c] || is_pore(now.network, c))
            continue;
          const Channel &ch = topology.channels[c];
          const double h    = solution.channel_half_width[c];
          const double dh   = 0.5 *
                            (solution.grain_velocity[ch.grains[1]] + L * F * ch.offset -
                             solution.grain_velocity[ch.grains[0]])
                                .dot(ch.normal);
          if (dh >= 0)
            continue;
          const double gap = h - d_half;
          if (gap <= parameters.closure_fraction * h)
          {
            // Within reach: land on the closure event.
            if (gap / -dh <= step)
            {
              step       = std::max(gap / -dh, 0.);
              closing[c] = 1;
            }
          }
          else
            step = std::min(step, parameters.closure_fraction * h / -dh);
        }
        if (!(step > 1e-14 * dt) && std::find(closing.begin(), closing.end(), 1) == closing.end())
        {
          out.status = MicroStatus::failed;
          out.reason = where() + ": step underflow (" + std::to_string(step) + " s)";
          return out;
        }
        if (parameters.tear_velocity_ratio > 0 && rate > 0)
        {
          const Point x0 = topology.grains[0].nucleus + now.network.displacement[0];
          for (unsigned g = 0; g < topology.n_grains(); ++g)
          {
            const Point x = topology.grains[g].nucleus + now.network.displacement[g];
            const double fluctuation = (solution.grain_velocity[g] - L * (x - x0)).norm();
            if (fluctuation > parameters.tear_velocity_ratio * rate * topology.box.width)
            {
              std::ostringstream s;
              s << where() << ": grain " << g << " moves at " << fluctuation
                << " m/s beyond the macroscopic motion (more than "
                << parameters.tear_velocity_ratio << " |D| L): the RVE has torn";
              out.status = MicroStatus::torn;
              out.reason = s.str();
              return out;
            }
          }
        }
        // Forward Euler on the grains and on F: dF/dt = D F.
        for (unsigned g = 0; g < topology.n_grains(); ++g)
          now.network.displacement[g] += step * solution.grain_velocity[g];
        now.network.displacement_gradient += step * L * F;
        t += step;
        now.time = t_start + t;
        ++n_steps;
        ++now.n_steps;
        now.last_step = step;
        if (solidifying)
        {
          const double T = input.temperature_start +
                           (input.temperature_end - input.temperature_start) * std::min(t / dt, 1.);
          now.solidification->advance(T,
                                      step,
                                      mechanical_openings(topology, now.network),
                                      1e-7);
          for (unsigned c = 0; c < topology.n_channels(); ++c)
            now.network.bridged[c] |= now.solidification->bridged()[c];
          system->set_solid_state(now.solidification->solid_state());
          fixed->set_solid_state(now.solidification->solid_state());
        }
        // Films at d/2 bridge (the coalescence of films pressed shut).
        for (unsigned c = 0; c < topology.n_channels(); ++c)
          if (!now.network.bridged[c] &&
              (closing[c] ||
               channel_geometry(topology, solid(), system->faces(), now.network, c).h <=
                   d_half * (1 + 1e-7)))
            now.network.bridged[c] = 1;
      }
      report(conditions, out);
    }
    catch (const LockedError &e)
    {
      out.status = MicroStatus::locked;
      out.reason = where() + ": " + e.what();
    }
    catch (const MechanicsError &e)
    {
      out.status = MicroStatus::failed;
      out.reason = where() + ": " + e.what();
    }
    catch (const SolverError &e)
    {
      out.status = MicroStatus::failed;
      out.reason = where() + ": " + e.what();
    }
    out.n_steps = n_steps;
    return out;
  }

  void
  GranularRve::Impl::report(const BoundaryConditions &conditions, MacroOutput &out)
  {
    std::vector<double> shrinkage;
    if (parameters.solidify_during_load && now.solidification)
      shrinkage = now.solidification->shrinkage_velocities();
    system->solve(now.network, conditions, shrinkage, solution);
    const MacroAverages &a = solution.macro;
    const auto voigt = [](const Eigen::Matrix2d &s)
    { return std::array<double, 3>{ { s(0, 0), s(1, 1), s(0, 1) } }; };
    out.stress            = voigt(a.stress);
    out.effective_stress  = voigt(a.effective_stress);
    const Eigen::Matrix3d T = system->macro_tangent(now.network, conditions);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 3; ++c)
        out.tangent[r][c] = T(r, c);
    const Eigen::Matrix2d K =
        periodic_permeability(*fixed, now.network, parameters.mechanics.material.viscosity);
    out.permeability  = { { K(0, 0), K(1, 1), 0.5 * (K(0, 1) + K(1, 0)) } };
    out.liquid_supply = a.liquid_supply;
    out.dissipation   = a.dissipation;
    out.solid_fraction = micro::solid_fraction(topology, solid());
    out.pore_fraction  = 0; // no pores nucleate in the macro load case (cavitation tears instead)
    double margin      = INFINITY;
    unsigned worst     = invalid_index;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (now.network.bridged[c] || is_pore(now.network, c))
        continue;
      const Channel &ch = topology.channels[c];
      const double p    = 0.5 * (solution.vertex_pressure[ch.vertices[0]] +
                                 solution.vertex_pressure[ch.vertices[1]]);
      const double m    = p - cavitation_pressure(parameters.mechanics, solution.channel_half_width[c]);
      if (m < margin)
      {
        margin = m;
        worst  = c;
      }
    }
    out.cavitation_margin = margin;
    if (parameters.cavitation_tears && margin < 0)
    {
      std::ostringstream s;
      s << "the liquid of channel " << worst << " is " << -margin
        << " Pa below its cavitation pressure at t = " << now.time << " s: a pore nucleates (torn)";
      out.status = MicroStatus::torn;
      out.reason = s.str();
    }
  }

  void
  GranularRve::save(std::ostream &out) const
  {
    const Impl &m = *impl;
    BinaryWriter w;
    for (const auto &[name, value] : fingerprint(m.parameters))
      w.put(value);
    std::vector<double> nuclei;
    for (const Point &p : m.nuclei.positions)
    {
      nuclei.push_back(p.x());
      nuclei.push_back(p.y());
    }
    w.put_vector(nuclei);
    w.put_vector(m.nuclei.orientations);
    std::vector<double> displacement;
    for (const Point &u : m.now.network.displacement)
    {
      displacement.push_back(u.x());
      displacement.push_back(u.y());
    }
    w.put_vector(displacement);
    for (unsigned k = 0; k < 4; ++k)
      w.put(m.now.network.displacement_gradient.data()[k]);
    w.put_vector(m.now.network.bridged);
    w.put_vector(m.now.network.pore);
    w.put_vector(m.now.network.pore_pressure);
    w.put(m.now.time);
    w.put(m.now.n_steps);
    w.put(m.now.last_step);
    w.put<std::uint8_t>(m.now.solidification.has_value());
    if (m.now.solidification)
      m.now.solidification->write_state(w);
    write_binary_file(out, state_magic, format_version, HOTTEAR_VERSION, w.data());
  }

  void
  GranularRve::load(std::istream &in, const std::string &file_name)
  {
    Impl &m = *impl;
    BinaryReader r(read_binary_file(in, state_magic, format_version, file_name), file_name);
    for (const auto &[name, value] : fingerprint(m.parameters))
    {
      const double saved = r.get<double>(name);
      if (saved != value)
      {
        std::ostringstream s;
        s << "incompatible: written for " << name << " = " << saved << ", this RVE has " << value;
        r.fail(s.str());
      }
    }
    const unsigned n = m.topology.n_grains();
    const auto nuclei = r.get_vector<double>("the nuclei", 2 * n);
    for (unsigned g = 0; g < n; ++g)
      if (nuclei[2 * g] != m.nuclei.positions[g].x() || nuclei[2 * g + 1] != m.nuclei.positions[g].y())
        r.fail("incompatible: nucleus " + std::to_string(g) + " differs from this RVE's");
    if (r.get_vector<double>("the orientations", n) != m.nuclei.orientations)
      r.fail("incompatible: the grain orientations differ from this RVE's");
    RveMutableState s;
    const auto displacement = r.get_vector<double>("the displacements", 2 * n);
    s.network.displacement.resize(n);
    for (unsigned g = 0; g < n; ++g)
      s.network.displacement[g] = Point(displacement[2 * g], displacement[2 * g + 1]);
    for (unsigned k = 0; k < 4; ++k)
      s.network.displacement_gradient.data()[k] = r.get<double>("the displacement gradient");
    const unsigned n_channels = m.topology.n_channels();
    s.network.bridged       = r.get_vector<char>("the bridges", n_channels);
    s.network.pore          = r.get_vector_up_to<char>("the pores", n_channels);
    s.network.pore_pressure = r.get_vector_up_to<double>("the pore pressures", n_channels);
    s.time                  = r.get<double>("the time");
    s.n_steps               = r.get<unsigned>("the step count");
    s.last_step             = r.get<double>("the last step");
    const bool solidifying  = r.get<std::uint8_t>("the solidification flag") != 0;
    if (solidifying != m.parameters.solidify)
      r.fail("incompatible: the solidification state does not match the parameters");
    if (solidifying)
    {
      s.solidification.emplace(*m.now.solidification); // same topology and parameters
      s.solidification->read_state(r);
    }
    r.expect_end();
    m.now    = std::move(s);
    m.before = m.now;
    m.rebuild_systems();
  }
} // namespace hottear::micro
