#include <macro/feeding/permeability.h>

#include <coupling/casting/dummy_rve.h>

#include <cmath>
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
    constexpr std::uint32_t dummy_tag = 0x44554d31; // "DUM1"
  }

  DummyRve::DummyRve(const Settings &settings,
                     const unsigned int seed,
                     const double start_time,
                     const double temperature)
      : settings(settings), seed(seed)
  {
    state.time           = start_time;
    state.temperature    = temperature;
    state.solid_fraction = settings.solid_fraction(temperature);
    failures_left        = settings.failure_time > 0. ? settings.failure_count : 0;
    previous             = state;
  }

  std::array<std::array<double, 3>, 3>
  DummyRve::viscosity(const std::array<double, 3> &d) const
  {
    // The macro LinearViscousLaw in plane strain, Voigt with engineering shear.
    double factor = settings.viscosity_factor;
    if (settings.rate_exponent != 1.)
    {
      const double rate = std::sqrt(d[0] * d[0] + d[1] * d[1] + 2. * d[2] * d[2]);
      factor *= std::pow(std::max(rate, settings.reference_rate) / settings.reference_rate,
                         settings.rate_exponent - 1.);
    }
    const double eta = factor * settings.shear_viscosity, zeta = factor * settings.bulk_viscosity;
    std::array<std::array<double, 3>, 3> v{};
    v[0][0] = v[1][1] = zeta + 4. / 3. * eta;
    v[0][1] = v[1][0] = zeta - 2. / 3. * eta;
    v[2][2]           = eta;
    return v;
  }

  micro::MacroOutput
  DummyRve::advance(const micro::MacroInput &input, const double dt)
  {
    previous = state;
    micro::MacroOutput out;
    const double end = state.time + dt;
    // An injected failure: the state is left as it was (the caller restores).
    if (failures_left > 0 && state.time < settings.failure_time &&
        settings.failure_time <= end * (1. + 1e-12))
    {
      --failures_left;
      out.status = micro::MicroStatus::failed;
      std::ostringstream reason;
      reason << "injected failure (Coupling/Dummy/Failure) in the step from t = " << state.time
             << " s to " << end << " s";
      out.reason = reason.str();
      return out;
    }
    const auto &d          = input.strain_rate;
    const double trace     = d[0] + d[1];
    const double gs_before = state.solid_fraction;
    state.time             = end;
    state.temperature      = input.temperature_end;
    state.solid_fraction   = settings.solid_fraction(input.temperature_end);
    for (unsigned int i = 0; i < 3; ++i)
      state.strain[i] += d[i] * dt;
    ++state.n_steps;

    const auto v                  = viscosity(d);
    const double voigt_rate[3]    = { d[0], d[1], 2. * d[2] };
    for (unsigned int i = 0; i < 3; ++i)
    {
      double s = 0.;
      for (unsigned int j = 0; j < 3; ++j)
        s += v[i][j] * voigt_rate[j];
      out.effective_stress[i] = s;
      out.tangent[i]          = v[i];
    }
    out.stress    = out.effective_stress;
    out.stress[0] -= input.liquid_pressure;
    out.stress[1] -= input.liquid_pressure;
    const double k = macro::KozenyCarman<2>(settings.permeability_length,
                                            settings.kozeny_carman_constant)
                         .scalar(state.solid_fraction);
    out.permeability      = { { k, k, 0. } };
    out.liquid_supply     = trace * settings.size * settings.size;
    out.cavitation_margin = input.liquid_pressure - settings.cavitation_pressure;
    if (out.cavitation_margin <= 0.)
      state.pore_fraction += std::max(0., trace) * dt +
                             settings.shrinkage * std::max(0., state.solid_fraction - gs_before);
    state.torn = state.torn || state.pore_fraction >= settings.tear_pore_fraction;
    out.pore_fraction  = state.pore_fraction;
    out.solid_fraction = state.solid_fraction;
    out.dissipation =
        out.effective_stress[0] * d[0] + out.effective_stress[1] * d[1] + 2. * out.effective_stress[2] * d[2];
    out.n_steps = 1;
    if (state.torn)
    {
      out.status = micro::MicroStatus::torn;
      std::ostringstream reason;
      reason << "pore fraction " << state.pore_fraction << " >= Coupling/Dummy/Tear pore fraction "
             << settings.tear_pore_fraction;
      out.reason = reason.str();
    }
    return out;
  }

  void
  DummyRve::restore()
  {
    state = previous;
  }

  void
  DummyRve::save(std::ostream &out) const
  {
    const auto put = [&](const auto &value)
    { out.write(reinterpret_cast<const char *>(&value), sizeof(value)); };
    put(dummy_tag);
    put(seed);
    for (const State *s : { &state, &previous })
    {
      put(s->time);
      put(s->temperature);
      put(s->solid_fraction);
      put(s->strain);
      put(s->pore_fraction);
      put(s->n_steps);
      put(static_cast<std::uint8_t>(s->torn));
    }
  }

  void
  DummyRve::load(std::istream &in)
  {
    const auto get = [&](auto &value)
    { in.read(reinterpret_cast<char *>(&value), sizeof(value)); };
    std::uint32_t tag = 0;
    get(tag);
    if (!in || tag != dummy_tag)
      throw std::runtime_error("not a dummy RVE state (RVE = dummy was not the RVE that saved it)");
    // The seed is the saving RVE's; a state may come from another point
    // (reuse of work: a similar point's state is taken over).
    unsigned int saved_seed = 0;
    get(saved_seed);
    for (State *s : { &state, &previous })
    {
      std::uint8_t torn = 0;
      get(s->time);
      get(s->temperature);
      get(s->solid_fraction);
      get(s->strain);
      get(s->pore_fraction);
      get(s->n_steps);
      get(torn);
      s->torn = torn != 0;
    }
    if (!in)
      throw std::runtime_error("the dummy RVE state is truncated");
  }
} // namespace hottear::coupling
