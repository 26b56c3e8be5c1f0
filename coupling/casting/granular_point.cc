#include <macro/feeding/permeability.h>

#include <micro/microstructure/nuclei.h>

#include <coupling/casting/granular_point.h>

#include <cstdint>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace hottear::coupling
{
  namespace
  {
    /** The format's tag: load() refuses anything else. */
    constexpr std::uint32_t granular_tag = 0x47525031; // "GRP1"

    template <typename T>
    void
    put(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }
    template <typename T>
    void
    get(std::istream &in, T &value)
    {
      in.read(reinterpret_cast<char *>(&value), sizeof(T));
    }
    void
    put_string(std::ostream &out, const std::string &s)
    {
      put(out, static_cast<std::uint64_t>(s.size()));
      out.write(s.data(), s.size());
    }
    std::string
    get_string(std::istream &in)
    {
      std::uint64_t n = 0;
      get(in, n);
      if (!in || n > (1ull << 34))
        throw std::runtime_error("granular point state: a corrupt length");
      std::string s(n, '\0');
      in.read(s.data(), n);
      return s;
    }

    void
    put_output(std::ostream &out, const micro::MacroOutput &o)
    {
      put(out, static_cast<std::int32_t>(o.status));
      put_string(out, o.reason);
      put(out, o.stress);
      put(out, o.effective_stress);
      put(out, o.tangent);
      put(out, o.permeability);
      put(out, o.liquid_supply);
      put(out, o.cavitation_margin);
      put(out, o.pore_fraction);
      put(out, o.solid_fraction);
      put(out, o.dissipation);
      put(out, o.n_steps);
      put(out, o.shrinkage_stress);
      put(out, o.shrinkage_power);
    }
    void
    get_output(std::istream &in, micro::MacroOutput &o)
    {
      std::int32_t status = 0;
      get(in, status);
      o.status = static_cast<micro::MicroStatus>(status);
      o.reason = get_string(in);
      get(in, o.stress);
      get(in, o.effective_stress);
      get(in, o.tangent);
      get(in, o.permeability);
      get(in, o.liquid_supply);
      get(in, o.cavitation_margin);
      get(in, o.pore_fraction);
      get(in, o.solid_fraction);
      get(in, o.dissipation);
      get(in, o.n_steps);
      get(in, o.shrinkage_stress);
      get(in, o.shrinkage_power);
    }
  } // namespace

  GranularPoint::GranularPoint(const micro::GranularRveParameters &rve,
                               const DummyRve::Settings &liquid,
                               const double window_lower,
                               const double start_time,
                               const double /*temperature*/)
      : parameters(rve), settings(liquid), window_lower(window_lower)
  {
    const double edge =
        micro::box_edge_for(parameters.nuclei.n_grains, parameters.nuclei.mean_grain_diameter);
    area       = edge * edge;
    state.time = start_time;
    previous   = state;
  }

  GranularPoint::~GranularPoint() = default;

  void
  GranularPoint::build()
  {
    micro::GranularRveParameters p = parameters;
    if (p.solidify)
    {
      p.initial_temperature   = state.build_temperature;
      p.target_solid_fraction = 0.;
      p.cooling_rate          = state.build_cooling_rate;
    }
    else
      p.solid_fraction = state.build_solid_fraction;
    rve = std::make_unique<micro::GranularRve>(p);
  }

  micro::MacroOutput
  GranularPoint::liquid(const micro::MacroInput &input) const
  {
    // No solid skeleton: the liquid's own viscous stress (~1e-3 Pa s times
    // the rate) is negligible beside P.
    micro::MacroOutput out;
    const auto &d  = input.strain_rate;
    out.stress     = { { -input.liquid_pressure, -input.liquid_pressure, 0. } };
    out.solid_fraction = settings.solid_fraction(input.temperature_end);
    const double k = macro::KozenyCarman<2>(settings.permeability_length, settings.kozeny_carman_constant)
                         .scalar(out.solid_fraction);
    out.permeability      = { { k, k, 0. } };
    out.liquid_supply     = (d[0] + d[1]) * area;
    out.cavitation_margin = input.liquid_pressure - settings.cavitation_pressure;
    out.n_steps           = 0;
    return out;
  }

  micro::MacroOutput
  GranularPoint::advance(const micro::MacroInput &input, const double dt)
  {
    previous     = state;
    rve_advanced = false;
    if (state.stopped)
    {
      micro::MacroOutput out = state.held;
      out.n_steps            = 0;
      state.time += dt;
      return out;
    }
    const double T0 = input.temperature_start, T1 = input.temperature_end;
    const double gs0 = settings.solid_fraction(T0), gs1 = settings.solid_fraction(T1);
    if (state.liquidus_time < 0. && !state.built && gs0 <= 0. && gs1 > 0. && T0 > T1)
    {
      // The liquidus of the casting's path between T1 and T0 (g_s is monotone).
      double above = T0, below = T1;
      for (unsigned int k = 0; k < 60; ++k)
      {
        const double mid = 0.5 * (above + below);
        (settings.solid_fraction(mid) > 0. ? below : above) = mid;
      }
      state.liquidus_temperature = above;
      state.liquidus_time        = state.time + dt * (T0 - above) / (T0 - T1);
    }
    if (!state.built && gs0 >= window_lower)
    {
      // The first call in the window: the mean cooling rate since the
      // liquidus crossing, or (a point first seen in the mush) this step's.
      double rate = -1.;
      if (state.liquidus_time >= 0. && state.time > state.liquidus_time && T0 < state.liquidus_temperature)
        rate = (T0 - state.liquidus_temperature) / (state.time - state.liquidus_time);
      else if (T1 < T0)
        rate = (T1 - T0) / dt;
      state.built                = true;
      state.build_temperature    = T0;
      state.build_cooling_rate   = rate;
      state.build_solid_fraction = gs0;
      try
      {
        build();
      }
      catch (...)
      {
        state = previous;
        rve.reset();
        throw;
      }
    }
    micro::MacroOutput out;
    if (state.built)
    {
      out          = rve->advance(input, dt);
      rve_advanced = true;
      if (out.status == micro::MicroStatus::torn || out.status == micro::MicroStatus::locked)
      {
        state.stopped = true;
        state.held    = out;
      }
    }
    else
      out = liquid(input);
    state.time += dt;
    return out;
  }

  void
  GranularPoint::restore()
  {
    if (!previous.built)
      rve.reset();
    else if (rve_advanced)
      rve->restore();
    rve_advanced = false;
    state        = previous;
  }

  void
  GranularPoint::save(std::ostream &out) const
  {
    put(out, granular_tag);
    for (const State *s : { &state, &previous })
    {
      put(out, s->time);
      put(out, s->liquidus_time);
      put(out, s->liquidus_temperature);
      put(out, static_cast<std::uint8_t>(s->built));
      put(out, s->build_temperature);
      put(out, s->build_cooling_rate);
      put(out, s->build_solid_fraction);
      put(out, static_cast<std::uint8_t>(s->stopped));
      put_output(out, s->held);
    }
    // A stopped (locked or torn) RVE is never advanced again: its held
    // output is the state (and micro refuses to load a locked network).
    std::ostringstream bytes;
    if (rve && !state.stopped)
      rve->save(bytes);
    put_string(out, bytes.str());
  }

  void
  GranularPoint::load(std::istream &in)
  {
    std::uint32_t tag = 0;
    get(in, tag);
    if (!in || tag != granular_tag)
      throw std::runtime_error("not a granular RVE point state (RVE = granular was not the RVE that saved it)");
    const State current = state;
    for (State *s : { &state, &previous })
    {
      std::uint8_t flag = 0;
      get(in, s->time);
      get(in, s->liquidus_time);
      get(in, s->liquidus_temperature);
      get(in, flag);
      s->built = flag;
      get(in, s->build_temperature);
      get(in, s->build_cooling_rate);
      get(in, s->build_solid_fraction);
      get(in, flag);
      s->stopped = flag;
      get_output(in, s->held);
    }
    const std::string bytes = get_string(in);
    if (!in)
      throw std::runtime_error("granular point state: truncated");
    rve_advanced = false;
    if (!state.built || state.stopped)
    {
      rve.reset();
      return;
    }
    // The same construction: keep the RVE (its engine and systems), else rebuild it.
    if (!rve || !current.built || current.build_temperature != state.build_temperature ||
        current.build_cooling_rate != state.build_cooling_rate ||
        current.build_solid_fraction != state.build_solid_fraction)
      build();
    std::istringstream rve_in(bytes);
    rve->load(rve_in, "the granular RVE state");
  }
} // namespace hottear::coupling
