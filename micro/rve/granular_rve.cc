#include <micro/base/binary_io.h>
#include <micro/base/exceptions.h>
#include <micro/mechanics/step_engine.h>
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
               { "scheme", double(p.steps.scheme) },
               { "step control", double(p.steps.control) },
               { "max strain increment", p.steps.max_strain_increment },
               { "closure fraction", p.steps.closure_fraction },
               { "nucleate pores", double(p.nucleate_pores) },
               { "cavitation tears", double(p.cavitation_tears) },
               { "tear velocity ratio", p.steps.tear_velocity_ratio },
               { "lock resistance ratio", p.steps.lock_resistance_ratio },
               { "balance tolerance", p.steps.balance_tolerance },
               { "closure tolerance", p.steps.closure_tolerance },
               { "nucleation tolerance", p.steps.nucleation_tolerance },
               { "step tolerance", p.steps.tolerance },
               { "max steps", double(p.steps.max_steps) },
               { "temperature step", p.solidify ? p.temperature_step : 0. },
               { "pipe radius", p.mechanics.material.pipe_radius },
               { "minimum overlap", p.mechanics.material.minimum_overlap },
               { "pore gas pressure", p.mechanics.pore_gas_pressure },
               { "constraints", double(p.mechanics.constraints) },
               { "flux frame", double(p.mechanics.flux_frame) },
               { "penalty factor", p.mechanics.penalty_factor },
               { "partition coefficient", p.solidification.alloy.partition_coefficient },
               { "liquidus slope", p.solidification.alloy.liquidus_slope },
               { "nominal composition", p.solidification.alloy.nominal_composition },
               { "melting temperature", p.solidification.alloy.melting_temperature },
               { "solid diffusivity", p.solidification.alloy.solid_diffusivity },
               { "shrinkage", p.solidification.alloy.shrinkage },
               { "solidification model", double(p.solidification.model) },
               { "wedge cells", double(p.solidification.grid.n_cells) },
               { "boundary thickness", p.solidification.coalescence.boundary_thickness },
               { "high-angle energy", p.solidification.coalescence.high_angle_energy } };
    }

    void
    check_parameters(const GranularRveParameters &p)
    {
      const char *const kNoPoresUnderMacroLoad =
          "pore nucleation under a macroscopic load is not implemented (the pores' gauge shift "
          "balances only the liquid vertices, and the first step after a nucleation cannot be "
          "balanced): nucleate pores must be false";
      const auto require = [](const bool ok, const std::string &message)
      {
        if (!ok)
          throw InputError(message);
      };
      require(p.steps.max_strain_increment > 0, "the RVE's max strain increment must be positive");
      require(p.steps.closure_fraction > 0 && p.steps.closure_fraction < 1,
              "the RVE's closure fraction must lie in (0, 1)");
      require(p.solidify || (p.solid_fraction > 0 && p.solid_fraction < 1),
              "the RVE's solid fraction must lie in (0, 1)");
      require(!p.solidify || p.cooling_rate < 0, "the RVE's cooling rate must be negative");
      require(!p.solidify_during_load || p.solidify,
              "Solidify during load needs an RVE solidified from the liquid (solidify = true)");
      require(!p.nucleate_pores, kNoPoresUnderMacroLoad);
    }
  } // namespace

  struct GranularRve::Impl
  {
    GranularRveParameters parameters;
    Nuclei nuclei;
    Topology topology;
    SolidState frozen_solid;
    /** The solidification (kept cooling by the engine with solidify_during_load). */
    std::optional<RveSolidification> solidification;
    std::unique_ptr<MacroLoadCase> load;
    std::unique_ptr<StepEngine> engine;
    /** The state before the last advance (restore()). */
    StepEngine::Snapshot before;
    /** Separate systems for the tangent (the factorization at the end state) and K (grains fixed). */
    std::unique_ptr<NetworkSystem> system, fixed;
    NetworkSolution solution;

    const SolidState &
    solid() const
    {
      return solidification ? solidification->solid_state() : frozen_solid;
    }

    bool
    solidifying() const
    {
      return parameters.solidify_during_load && solidification;
    }

    /** A new engine (and systems) from the reference state or, for load(), a checkpoint. */
    void
    build(const NetworkState &initial)
    {
      EngineOptions options;
      options.cavitation   = parameters.nucleate_pores;
      options.coalescence  = parameters.solidification.coalescence;
      options.solidifying  = solidifying() ? &*solidification : nullptr;
      options.cooling_rate = parameters.cooling_rate;
      options.history_limit = parameters.history_records;
      engine = std::make_unique<StepEngine>(
          topology, solid(), parameters.mechanics, parameters.steps, *load, initial, options);
      system = std::make_unique<NetworkSystem>(topology, solid(), parameters.mechanics);
      fixed  = std::make_unique<NetworkSystem>(topology, solid(), parameters.mechanics);
      before = engine->snapshot();
    }

    MacroOutput
    advance(const MacroInput &input, double dt);
    /** Fills the averages of @p out at the current state (one solve, tangent, permeability). */
    void
    report(MacroOutput &out);
  };

  GranularRve::GranularRve(const GranularRveParameters &parameters) : impl(std::make_unique<Impl>())
  {
    check_parameters(parameters);
    Impl &m       = *impl;
    m.parameters  = parameters;
    m.nuclei      = generate_random_nuclei(parameters.nuclei);
    m.topology    = tessellate(m.nuclei, BoundaryKind::periodic);
    NetworkState initial = reference_state(m.topology);
    if (parameters.solidify)
    {
      m.solidification.emplace(m.topology, parameters.solidification);
      RveSolidification &rve = *m.solidification;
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
      initial.bridged = rve.bridged();
    }
    else
      m.frozen_solid = uniform_solid_state(m.topology, parameters.solid_fraction);
    m.load = std::make_unique<MacroLoadCase>(m.topology, parameters.mechanics, parameters.feeding, parameters.supply);
    m.build(initial);
  }

  GranularRve::~GranularRve() = default;

  const NetworkState &
  GranularRve::state() const
  {
    return impl->engine->result().final_state;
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
    return impl->solidification ? impl->solidification->temperature()
                                : std::numeric_limits<double>::quiet_NaN();
  }
  double
  GranularRve::time() const
  {
    return impl->engine->time();
  }
  unsigned
  GranularRve::n_steps() const
  {
    return impl->engine->result().n_steps;
  }

  unsigned
  GranularRve::n_solves() const
  {
    return impl->engine->result().n_solves;
  }

  MacroOutput
  GranularRve::advance(const MacroInput &input, const double dt)
  {
    if (!(dt > 0) || !std::isfinite(dt))
      throw std::invalid_argument("GranularRve::advance: the step must be positive and finite");
    return impl->advance(input, dt);
  }

  void
  GranularRve::restore()
  {
    impl->engine->restore(impl->before);
  }

  MacroOutput
  GranularRve::Impl::advance(const MacroInput &input, const double dt)
  {
    MacroOutput out;
    before                 = engine->snapshot();
    const double t         = engine->time();
    const unsigned n_start = engine->result().n_steps;
    load->set_input(strain_rate_tensor(input.strain_rate), input.liquid_pressure, t);
    if (solidifying())
      engine->set_cooling_rate((input.temperature_end - input.temperature_start) / dt);
    try
    {
      if (before.state.started)
      {
        // The engine's last solve was under the previous input: the new
        // step starts from a solve under this one (a fresh factorization,
        // as after a restore or a load: the runs repeat bitwise).
        // The system may still hold a rejected advance's solid state.
        StepEngine::Snapshot start = before;
        if (solidifying())
          system->set_solid_state(solid());
        system->forget_history();
        system->solve(start.state.result.final_state, load->conditions(t), start.state.shrinkage,
                      start.state.solution);
        engine->restore(start);
      }
      const RunStatus status = engine->advance_to(t + dt);
      if (status == RunStatus::completed)
        report(out);
      else
      {
        out.status = status == RunStatus::locked ? MicroStatus::locked :
                     status == RunStatus::torn   ? MicroStatus::torn :
                                                   MicroStatus::failed;
        out.reason = std::string(status_name(status)) + ": " + engine->result().end_reason;
      }
    }
    catch (const MechanicsError &e)
    {
      out.status = MicroStatus::failed;
      out.reason = e.what();
    }
    catch (const SolverError &e)
    {
      out.status = MicroStatus::failed;
      out.reason = e.what();
    }
    out.n_steps = engine->result().n_steps - n_start;
    return out;
  }

  void
  GranularRve::Impl::report(MacroOutput &out)
  {
    const NetworkState &state            = engine->result().final_state;
    const BoundaryConditions &conditions = load->conditions(engine->time());
    if (solidifying())
    {
      system->set_solid_state(solid());
      fixed->set_solid_state(solid());
    }
    system->solve(state, conditions, engine->engine_state().shrinkage, solution);
    const MacroAverages &a = solution.macro;
    const auto voigt = [](const Eigen::Matrix2d &s)
    { return std::array<double, 3>{ { s(0, 0), s(1, 1), s(0, 1) } }; };
    out.stress              = voigt(a.stress);
    out.effective_stress    = voigt(a.effective_stress);
    const Eigen::Matrix3d T = system->macro_tangent(state, conditions);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 3; ++c)
        out.tangent[r][c] = T(r, c);
    // The response is affine in D: sigma' = T e + sigma'_0, sigma'_0 the
    // stress of the shrinkage flow alone (D = 0, same geometry and P).
    const std::vector<double> &shrinkage = engine->engine_state().shrinkage;
    if (solidifying() && !shrinkage.empty())
    {
      BoundaryConditions still = conditions;
      still.macro.strain_rate.setZero();
      NetworkSolution alone;
      system->solve(state, still, shrinkage, alone);
      out.shrinkage_stress = voigt(alone.macro.effective_stress);
    }
    // Hill-Mandel holds for the part driven by D: what the micro scale
    // dissipates beyond sigma' : D is the shrinkage flow's.
    const Eigen::Matrix2d &D = conditions.macro.strain_rate;
    out.shrinkage_power      = a.dissipation - (a.effective_stress.cwiseProduct(D)).sum();
    const Eigen::Matrix2d K =
        periodic_permeability(*fixed, state, parameters.mechanics.material.viscosity);
    out.permeability   = { { K(0, 0), K(1, 1), 0.5 * (K(0, 1) + K(1, 0)) } };
    out.liquid_supply  = a.liquid_supply;
    out.dissipation    = a.dissipation;
    out.solid_fraction = micro::solid_fraction(topology, solid());
    const auto &history = engine->result().history;
    out.pore_fraction   = history.empty() ? 0. : history.back().pore_area / a.area;
    double margin       = INFINITY;
    unsigned worst      = invalid_index;
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      if (state.bridged[c] || is_pore(state, c))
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
    if (parameters.cavitation_tears && !parameters.nucleate_pores && margin < 0)
    {
      std::ostringstream s;
      s << "the liquid of channel " << worst << " is " << -margin
        << " Pa below its cavitation pressure at t = " << engine->time() << " s: a pore nucleates (torn)";
      out.status = MicroStatus::torn;
      out.reason = s.str();
    }
  }

  namespace
  {
    void
    put_points(BinaryWriter &w, const std::vector<Point> &points)
    {
      std::vector<double> xy;
      for (const Point &p : points)
      {
        xy.push_back(p.x());
        xy.push_back(p.y());
      }
      w.put_vector(xy);
    }

    std::vector<Point>
    get_points(BinaryReader &r, const char *item, const std::size_t n)
    {
      const auto xy = r.get_vector<double>(item, 2 * n);
      std::vector<Point> points(n);
      for (std::size_t k = 0; k < n; ++k)
        points[k] = Point(xy[2 * k], xy[2 * k + 1]);
      return points;
    }

    void
    put_events(BinaryWriter &w, const std::vector<std::pair<unsigned, double>> &events)
    {
      std::vector<unsigned> which;
      std::vector<double> when;
      for (const auto &[c, x] : events)
      {
        which.push_back(c);
        when.push_back(x);
      }
      w.put_vector(which);
      w.put_vector(when);
    }

    std::vector<std::pair<unsigned, double>>
    get_events(BinaryReader &r, const char *item, const std::size_t max_size)
    {
      const auto which = r.get_vector_up_to<unsigned>(item, max_size);
      const auto when  = r.get_vector<double>(item, which.size());
      std::vector<std::pair<unsigned, double>> events;
      for (std::size_t k = 0; k < which.size(); ++k)
        events.emplace_back(which[k], when[k]);
      return events;
    }
  } // namespace

  void
  GranularRve::save(std::ostream &out) const
  {
    const Impl &m = *impl;
    BinaryWriter w;
    for (const auto &[name, value] : fingerprint(m.parameters))
      w.put(value);
    put_points(w, m.nuclei.positions);
    w.put_vector(m.nuclei.orientations);
    // The load's last input (the strain measure continues from it).
    for (unsigned k = 0; k < 4; ++k)
      w.put(m.load->input_strain_rate().data()[k]);
    w.put(m.load->input_pressure());
    w.put(m.load->input_time());
    w.put(m.load->input_strain());
    // Everything the engine changes (EngineState) but its last solve, which
    // the next advance repeats under its own input.
    const EngineState &e = m.engine->engine_state();
    const RunResult &r   = e.result;
    w.put_vector(r.history);
    put_points(w, r.final_state.displacement);
    for (unsigned k = 0; k < 4; ++k)
      w.put(r.final_state.displacement_gradient.data()[k]);
    w.put_vector(r.final_state.bridged);
    w.put_vector(r.final_state.pore);
    w.put_vector(r.final_state.pore_pressure);
    w.put<std::uint8_t>(r.ended_early);
    w.put_string(r.end_reason);
    w.put(r.status);
    w.put(r.torn_strain);
    for (const unsigned n : { r.n_steps, r.n_rejected, r.n_located, r.n_solves })
      w.put(n);
    put_events(w, r.closures);
    put_events(w, r.held);
    put_events(w, r.slid_faces);
    put_events(w, r.pores);
    w.put(r.max_closure_error);
    w.put(r.max_film_loss);
    for (const double x :
         { e.t, e.dt_next, e.last_step, e.pore_supplied, e.last_pore_supply, e.initial_resistance })
      w.put(x);
    w.put_vector(e.shrinkage);
    w.put_vector(e.held);
    w.put_vector(e.slid);
    w.put<std::uint8_t>(e.started);
    w.put<std::uint8_t>(m.solidification.has_value());
    if (m.solidification)
      m.solidification->write_state(w);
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
    const unsigned n          = m.topology.n_grains();
    const unsigned n_channels = m.topology.n_channels();
    const auto nuclei         = get_points(r, "the nuclei", n);
    for (unsigned g = 0; g < n; ++g)
      if (nuclei[g] != m.nuclei.positions[g])
        r.fail("incompatible: nucleus " + std::to_string(g) + " differs from this RVE's");
    if (r.get_vector<double>("the orientations", n) != m.nuclei.orientations)
      r.fail("incompatible: the grain orientations differ from this RVE's");
    Eigen::Matrix2d D;
    for (unsigned k = 0; k < 4; ++k)
      D.data()[k] = r.get<double>("the strain rate");
    const double P            = r.get<double>("the pressure");
    const double input_time   = r.get<double>("the input's time");
    const double input_strain = r.get<double>("the input's strain");

    StepEngine::Snapshot snap;
    EngineState &e = snap.state;
    RunResult &res = e.result;
    res.history    = r.get_vector_up_to<StepRecord>("the history", std::size_t(1) << 32);
    res.final_state.displacement = get_points(r, "the displacements", n);
    for (unsigned k = 0; k < 4; ++k)
      res.final_state.displacement_gradient.data()[k] = r.get<double>("the displacement gradient");
    res.final_state.bridged       = r.get_vector<char>("the bridges", n_channels);
    res.final_state.pore          = r.get_vector_up_to<char>("the pores", n_channels);
    res.final_state.pore_pressure = r.get_vector_up_to<double>("the pore pressures", n_channels);
    res.ended_early               = r.get<std::uint8_t>("the end flag") != 0;
    res.end_reason                = r.get_string("the end reason");
    res.status                    = r.get<RunStatus>("the run status");
    res.torn_strain               = r.get<double>("the tear strain");
    res.n_steps                   = r.get<unsigned>("the step count");
    res.n_rejected                = r.get<unsigned>("the rejected steps");
    res.n_located                 = r.get<unsigned>("the located steps");
    res.n_solves                  = r.get<unsigned>("the solve count");
    res.closures                  = get_events(r, "the closures", n_channels);
    res.held                      = get_events(r, "the held films", n_channels);
    res.slid_faces                = get_events(r, "the slid faces", n_channels);
    res.pores                     = get_events(r, "the pores", n_channels);
    res.max_closure_error         = r.get<double>("the closure error");
    res.max_film_loss             = r.get<double>("the film loss");
    e.t                           = r.get<double>("the time");
    e.dt_next                     = r.get<double>("the next step");
    e.last_step                   = r.get<double>("the last step");
    e.pore_supplied               = r.get<double>("the pore supply");
    e.last_pore_supply            = r.get<double>("the pore supply rate");
    e.initial_resistance          = r.get<double>("the initial resistance");
    e.shrinkage                   = r.get_vector_up_to<double>("the shrinkage", n_channels);
    e.held                        = r.get_vector<char>("the held flags", n_channels);
    e.slid                        = r.get_vector<char>("the slid flags", n_channels);
    e.started                     = r.get<std::uint8_t>("the start flag") != 0;
    const bool solidified         = r.get<std::uint8_t>("the solidification flag") != 0;
    if (solidified != m.solidification.has_value())
      r.fail("incompatible: the solidification state does not match the parameters");
    if (solidified)
    {
      m.solidification->read_state(r);
      snap.solidification = *m.solidification;
    }
    r.expect_end();
    m.load->resume(D, P, input_time, input_strain);
    if (!m.solidifying())
      snap.solidification.reset();
    // The engine and the systems are kept: the engine's restore sets all it
    // changes (and forgets the solver's history); the systems take the
    // loaded solid.
    if (m.solidification)
    {
      m.system->set_solid_state(m.solid());
      m.fixed->set_solid_state(m.solid());
    }
    m.system->forget_history();
    m.system->solve(res.final_state, m.load->conditions(e.t), e.shrinkage, e.solution);
    m.engine->restore(snap);
    m.before = snap;
  }
} // namespace hottear::micro
