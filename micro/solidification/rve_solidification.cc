#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/solidification/rve_solidification.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace hottear::micro
{
  TemperatureHistory
  TemperatureHistory::constant_rate(const double start, const double rate)
  {
    if (!std::isfinite(start) || !std::isfinite(rate))
      throw InputError("a temperature history needs a finite start temperature and rate");
    TemperatureHistory h;
    h.points = { { 0., start } };
    h.rate   = rate;
    return h;
  }

  TemperatureHistory
  TemperatureHistory::table(std::vector<std::pair<double, double>> points)
  {
    if (points.empty())
      throw InputError("a temperature table needs at least one (time, temperature) point");
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const auto [t, T] = points[k];
      std::ostringstream m;
      if (!std::isfinite(t) || !std::isfinite(T) || !(T > 0))
        m << "temperature table point " << k << " = (" << t << " s, " << T
          << " K): times must be finite and temperatures positive";
      else if (k == 0 && t != 0)
        m << "temperature table point 0 is at " << t << " s: the table must start at 0 s";
      else if (k > 0 && !(t > points[k - 1].first))
        m << "temperature table point " << k << " at " << t << " s does not come after point " << k - 1 << " at "
          << points[k - 1].first << " s";
      if (!m.str().empty())
        throw InputError(m.str());
    }
    TemperatureHistory h;
    h.points = std::move(points);
    return h;
  }

  double
  TemperatureHistory::temperature(const double t) const
  {
    if (points.size() == 1)
      return points[0].second + rate * t;
    if (t <= points.front().first)
      return points.front().second;
    for (std::size_t k = 1; k < points.size(); ++k)
      if (t <= points[k].first)
      {
        const auto [t0, T0] = points[k - 1];
        const auto [t1, T1] = points[k];
        return T0 + (T1 - T0) * (t - t0) / (t1 - t0);
      }
    return points.back().second;
  }

  namespace
  {
    std::vector<double>
    triangle_heights(const Topology &topology, std::vector<unsigned> &face_triangle)
    {
      std::vector<double> heights;
      heights.reserve(topology.n_channels() + topology.n_boundary_faces());
      for (const Channel &c : topology.channels)
        heights.push_back(c.height);
      double mean = 0;
      for (const double h : heights)
        mean += h / std::max<std::size_t>(1, heights.size());
      face_triangle.assign(topology.n_boundary_faces(), invalid_index);
      for (unsigned f = 0; f < topology.n_boundary_faces(); ++f)
        if (topology.boundary_faces[f].height > 1e-9 * std::max(mean, 1e-12))
        {
          face_triangle[f] = static_cast<unsigned>(heights.size());
          heights.push_back(topology.boundary_faces[f].height);
        }
      return heights;
    }
  } // namespace

  RveSolidification::RveSolidification(const Topology &topology,
                                       const RveSolidificationParameters &parameters,
                                       const double initial_temperature)
    : topology(&topology)
    , parameters_(parameters)
    , triangles((check_coalescence(parameters.coalescence), triangle_heights(topology, face_triangle)),
                parameters.alloy,
                parameters.model,
                parameters.grid,
                initial_temperature)
  {
    if (parameters.corners.pipe_radius_from_corners && !parameters.corners.enabled)
      throw InputError(
          "Material/Pipe radius = auto takes the pipe radius from the rounded corners: it needs "
          "Solidification/Corner rounding = true (or give Material/Pipe radius in m).");
    misorientation_.resize(topology.n_channels());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      misorientation_[c] = misorientation(topology.grains[topology.channels[c].grains[0]].orientation,
                                          topology.grains[topology.channels[c].grains[1]].orientation);
    state.channel_solid_fraction.assign(topology.n_channels(), 0);
    state.face_solid_fraction.assign(topology.n_boundary_faces(), 0);
    bridged_.assign(topology.n_channels(), 0);
    closure_temperature_.assign(topology.n_channels(), std::numeric_limits<double>::quiet_NaN());
    advance(triangles.temperature(), 0);
  }

  void
  RveSolidification::advance(const double temperature, const double time_step)
  {
    advance(temperature, time_step, {}, 0);
  }

  void
  RveSolidification::advance(const double temperature,
                             const double time_step,
                             const std::vector<double> &opening,
                             const double tolerance)
  {
    if (!opening.empty() && opening.size() != topology->n_channels())
      throw std::invalid_argument("RveSolidification::advance: one opening per channel expected");
    if (time_step > 0)
      triangles.advance(temperature, time_step);
    time_ += time_step;
    const double T      = triangles.temperature();
    const double closed = 0.5 * parameters_.coalescence.coalescence_distance;
    const bool eutectic = triangles.eutectic_reached();
    for (unsigned c = 0; c < topology->n_channels(); ++c)
    {
      const double g = triangles.solid_fraction(c);
      const double H = topology->channels[c].height;
      const double o = opening.empty() ? 0. : opening[c];
      if (!bridged_[c] && H * (1 - std::sqrt(g)) + o <= closed * (1 + tolerance))
      {
        if (std::isnan(closure_temperature_[c]))
          closure_temperature_[c] = T;
        if (eutectic || T <= closure_temperature_[c] - bridging_undercooling(misorientation_[c], parameters_.coalescence))
          bridged_[c] = 1;
      }
      // A repulsive film waiting for its undercooling is held at h = d/2:
      // its solid stops where H(1 - sqrt g) + o = d/2. Pressed further by
      // the grains (o falls), the solid already there stays.
      const double rest = closed - o; // the part of d/2 the solid leaves
      const double held = rest > 0 && rest < H ? (1 - rest / H) * (1 - rest / H) : 1.;
      const double cap  = opening.empty() ? held : std::max(held, state.channel_solid_fraction[c]);
      state.channel_solid_fraction[c] = bridged_[c] ? g : std::min(g, cap);
    }
    for (unsigned f = 0; f < topology->n_boundary_faces(); ++f)
      state.face_solid_fraction[f] = face_triangle[f] == invalid_index ? 1. : triangles.solid_fraction(face_triangle[f]);
    if (parameters_.corners.enabled)
    {
      // One undercooling for the whole RVE (uniform temperature); the faces
      // cap the arcs corner by corner (solid_faces).
      state.corner_radius.assign(topology->n_vertices(),
                                 gibbs_thomson_corner_radius(parameters_.alloy, T));
      state.pipe_radius_from_corners = parameters_.corners.pipe_radius_from_corners;
    }
    // Once per step: with rounded corners it clips every cell.
    solid_fraction_ = micro::solid_fraction(*topology, state);
  }

  unsigned
  RveSolidification::n_bridges() const
  {
    return static_cast<unsigned>(std::count(bridged_.begin(), bridged_.end(), 1));
  }

  std::vector<double>
  RveSolidification::shrinkage_velocities() const
  {
    std::vector<double> w(topology->n_channels(), 0);
    for (unsigned c = 0; c < topology->n_channels(); ++c)
      if (!bridged_[c] && state.channel_solid_fraction[c] == triangles.solid_fraction(c))
        w[c] = parameters_.alloy.shrinkage * triangles.front_speed(c);
    return w;
  }

  double
  RveSolidification::solid_fraction() const
  {
    return solid_fraction_;
  }

  CoolingResult
  cool_to_solid_fraction(RveSolidification &rve,
                         const CoolingParameters &cooling,
                         const std::function<void(SolidificationRecord &)> &on_record)
  {
    const auto start = std::chrono::steady_clock::now();
    if (!(cooling.cooling_rate < 0))
      throw InputError("Solidification/Cooling rate = " + format_number(cooling.cooling_rate) +
                       ": the RVE must cool (a negative rate, K/s).");
    if (!(cooling.temperature_step > 0))
      throw InputError("Solidification/Temperature step = " + format_number(cooling.temperature_step) +
                       ": it must be positive (K).");
    if (!(cooling.target_solid_fraction > 0 && cooling.target_solid_fraction < 1))
      throw InputError("Solidification/Solid fraction = " + format_number(cooling.target_solid_fraction) +
                       ": it must lie in (0, 1).");
    CoolingResult result;
    const auto record = [&]() {
      SolidificationRecord r;
      r.time           = rve.time();
      r.temperature    = rve.temperature();
      r.solid_fraction = rve.solid_fraction();
      r.n_bridges      = rve.n_bridges();
      r.percolation    = percolation_statistics(rve.network(), rve.bridged(), cooling.feeding_sides);
      if (on_record)
        on_record(r);
      result.history.push_back(r);
    };
    record();
    const double target = cooling.target_solid_fraction;
    const double dt     = cooling.temperature_step / -cooling.cooling_rate;
    while (rve.solid_fraction() < target - 1e-6 && !rve.eutectic_reached())
    {
      const RveSolidification before = rve;
      const double T0                = rve.temperature();
      rve.advance(T0 - cooling.temperature_step, dt);
      if (rve.solid_fraction() > target + 1e-7)
      {
        // Locate the target within the step by bisection on its fraction.
        double lo = 0, hi = 1;
        for (int k = 0; k < 40; ++k)
        {
          const double s = 0.5 * (lo + hi);
          rve            = before;
          rve.advance(T0 - s * cooling.temperature_step, s * dt);
          const double gs = rve.solid_fraction();
          if (std::abs(gs - target) <= 1e-7)
            break;
          (gs < target ? lo : hi) = s;
        }
      }
      record();
    }
    // A target beyond the last liquid (the eutectic jump) is not reached.
    result.reached = std::abs(rve.solid_fraction() - target) <= 1e-6;
    for (std::size_t k = 1; k < result.history.size(); ++k)
    {
      const auto &a = result.history[k - 1], &b = result.history[k];
      const double fa = a.percolation.isolated_channel_fraction, fb = b.percolation.isolated_channel_fraction;
      if (fb >= 0.01)
      {
        result.gs_1pct_isolated =
          fa >= 0.01 ? b.solid_fraction : a.solid_fraction + (0.01 - fa) / (fb - fa) * (b.solid_fraction - a.solid_fraction);
        break;
      }
    }
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
} // namespace hottear::micro
