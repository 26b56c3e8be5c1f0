#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/solidification/wedge_solidification.h>

#include <algorithm>
#include <cmath>

namespace hottear::micro
{
  namespace
  {
    /** Smallest liquid fraction the sub-step control scales with (the lever limit reaches g = 1).
     */
    constexpr double liquid_floor = 1e-3;
    /** Largest ratio of two consecutive BDF2 steps (zero-stable below 1 + sqrt 2). */
    constexpr double bdf2_growth = 2.;
  } // namespace

  WedgeSolidificationBatch::WedgeSolidificationBatch(std::vector<double> heights_,
                                                     const AlloyParameters &alloy,
                                                     const SolidificationModel model,
                                                     const WedgeGrid &grid_,
                                                     const double initial_temperature)
      : alloy_(alloy), model_(model), grid(grid_), geometry(grid_),
        temperature_(std::isnan(initial_temperature) ? liquidus_temperature(alloy)
                                                     : initial_temperature),
        heights(std::move(heights_))
  {
    check_alloy(alloy_);
    const double liquidus = liquidus_temperature(alloy_);
    if (!(temperature_ >= liquidus) || !std::isfinite(temperature_))
      throw InputError("Initial temperature = " + format_number(temperature_) +
                       " K: the triangles start fully liquid, at or above the liquidus " +
                       format_number(liquidus) + " K.");
    for (std::size_t t = 0; t < heights.size(); ++t)
      if (!(heights[t] > 0) || !std::isfinite(heights[t]))
        throw InputError("Triangle height = " + format_number(heights[t]) + " m (triangle " +
                         std::to_string(t) + "): it must be > 0.");
    const std::size_t n = heights.size();
    solid_fractions_.assign(n, 0.);
    front_speeds_.assign(n, 0.);
    eutectic_fractions_.assign(n, 0.);
    rates.assign(n, 0.);
    previous_fractions.assign(n, 0.);
    previous_steps.assign(n, 0.);
    flags.assign(n, 0);
    if (model_ == SolidificationModel::back_diffusion)
    {
      const double c_solid = alloy_.partition_coefficient * alloy_.nominal_composition;
      profiles.assign(n * geometry.n_cells, c_solid);
      if (grid.time_scheme == DiffusionScheme::bdf2)
        previous_profiles.assign(n * geometry.n_cells, c_solid);
      trial_profile.resize(geometry.n_cells);
      workspace.resize(geometry.n_cells);
    }
  }

  double
  WedgeSolidificationBatch::liquid_composition() const
  {
    if (eutectic_)
      return eutectic_composition(alloy_);
    return std::max(alloy_.nominal_composition, micro::liquid_composition(alloy_, temperature_));
  }

  double
  WedgeSolidificationBatch::front_position(const unsigned t) const
  {
    return heights[t] * std::sqrt(solid_fractions_[t]);
  }

  double
  WedgeSolidificationBatch::half_width(const unsigned t) const
  {
    return heights[t] * (1 - std::sqrt(solid_fractions_[t]));
  }

  double
  WedgeSolidificationBatch::mean_solid_composition(const unsigned t) const
  {
    const double c_0 = alloy_.nominal_composition, k = alloy_.partition_coefficient;
    switch (model_)
    {
    case SolidificationModel::back_diffusion:
    {
      const double *c = profile(t);
      double mean     = 0;
      for (unsigned i = 0; i < geometry.n_cells; ++i)
        mean += geometry.weights[i] * c[i];
      return mean;
    }
    case SolidificationModel::lever:
      return fully_solid(t) ? c_0 : k * liquid_composition();
    case SolidificationModel::scheil:
    default:
    {
      const double f_e = eutectic_fractions_[t];
      if (eutectic_)
        return (c_0 - f_e * eutectic_composition(alloy_)) / (1 - f_e);
      const double g = solid_fractions_[t];
      return g > 0 ? (c_0 - liquid_composition() * (1 - g)) / g : k * c_0;
    }
    }
  }

  double
  WedgeSolidificationBatch::total_solute(const unsigned t) const
  {
    const double primary = mean_solid_composition(t);
    if (eutectic_)
    {
      const double f_e = eutectic_fractions_[t];
      return (1 - f_e) * primary + f_e * eutectic_composition(alloy_);
    }
    const double g = solid_fractions_[t];
    return g * primary + (1 - g) * liquid_composition();
  }

  std::vector<double>
  WedgeSolidificationBatch::solid_profile(const unsigned t) const
  {
    if (model_ != SolidificationModel::back_diffusion)
      return {};
    return std::vector<double>(profile(t), profile(t) + geometry.n_cells);
  }

  std::size_t
  WedgeSolidificationBatch::bytes_per_triangle() const
  {
    const std::size_t scalars = 7 * sizeof(double) + sizeof(std::uint8_t);
    const std::size_t cells   = n_triangles() ? (profiles.size() + previous_profiles.size()) /
                                                  n_triangles() * sizeof(double)
                                              : 0;
    return scalars + cells;
  }

  double
  WedgeSolidificationBatch::closed_form_fraction(const double temperature) const
  {
    // From the composition rather than scheil/lever_solid_fraction(T), which
    // count T_E itself as solid: here T_E is approached from above.
    const double c_0 = alloy_.nominal_composition, k = alloy_.partition_coefficient;
    const double c_l = std::clamp(
        micro::liquid_composition(alloy_, temperature), c_0, eutectic_composition(alloy_));
    if (model_ == SolidificationModel::scheil)
      return 1 - std::pow(c_l / c_0, 1 / (k - 1));
    return std::min(1., (1 - c_0 / c_l) / (1 - k));
  }

  void
  WedgeSolidificationBatch::advance(const double temperature, const double time_step)
  {
    if (!std::isfinite(temperature) || !(temperature > 0))
      throw InputError("Temperature = " + format_number(temperature) + " K: it must be > 0.");
    if (!(time_step > 0) || !std::isfinite(time_step))
      throw InputError("Time step = " + format_number(time_step) + " s: it must be > 0.");
    n_substeps_ = n_newton_iterations_ = 0;
    max_substeps_                      = 0;
    const unsigned n                   = n_triangles();
    if (eutectic_)
    {
      temperature_ = temperature;
      std::fill(front_speeds_.begin(), front_speeds_.end(), 0.);
      return;
    }
    for (unsigned t = 0; t < n; ++t)
      front_speeds_[t] = front_position(t); // x at the start, for the speed below

    // The eutectic is common to all triangles: stop at T_E, then turn the rest eutectic.
    const double start = temperature_, t_e = alloy_.eutectic_temperature;
    const bool to_eutectic = temperature <= t_e;
    const double end       = to_eutectic ? t_e : temperature;
    const double step = to_eutectic ? time_step * (start - t_e) / (start - temperature) : time_step;
    if (step > 0)
    {
      if (model_ == SolidificationModel::back_diffusion)
        for (unsigned t = 0; t < n; ++t)
          advance_triangle(t, start, end, step);
      else
      {
        // State functions of T: heating remelts even a fully solid triangle.
        const double g = closed_form_fraction(end);
        std::fill(solid_fractions_.begin(), solid_fractions_.end(), g);
        std::fill(flags.begin(), flags.end(), g >= 1 ? complete_flag : std::uint8_t(0));
      }
    }
    if (to_eutectic)
    {
      // The liquid left at T_E turns eutectic.
      for (unsigned t = 0; t < n; ++t)
      {
        eutectic_fractions_[t] = fully_solid(t) ? 0. : 1 - solid_fractions_[t];
        solid_fractions_[t]    = 1;
      }
      eutectic_ = true;
    }
    temperature_ = temperature;
    for (unsigned t = 0; t < n; ++t)
      front_speeds_[t] = (front_position(t) - front_speeds_[t]) / time_step;
  }

  void
  WedgeSolidificationBatch::set_lever_state(const unsigned t, const double temperature)
  {
    const double g = lever_solid_fraction(alloy_, temperature);
    const double c_l =
        std::max(alloy_.nominal_composition, micro::liquid_composition(alloy_, temperature));
    solid_fractions_[t] = g;
    previous_steps[t]   = 0;
    std::fill(profile(t), profile(t) + geometry.n_cells, alloy_.partition_coefficient * c_l);
  }

  void
  WedgeSolidificationBatch::advance_triangle(const unsigned t,
                                             const double start,
                                             const double end,
                                             const double step)
  {
    if (fully_solid(t))
      return;
    const double k = alloy_.partition_coefficient, c_0 = alloy_.nominal_composition;
    const double g_nucleus = grid.nucleus_solid_fraction;
    const unsigned n_cells = geometry.n_cells;
    const bool bdf2        = grid.time_scheme == DiffusionScheme::bdf2;
    const double cooling   = (end - start) / step; // K/s
    auto temperature_at    = [&](const double s)
    { return s >= step ? end : start + (end - start) * (s / step); };
    double &g          = solid_fractions_[t];
    double time        = 0;
    unsigned n_substep = 0;
    while (time < step)
    {
      if (g < g_nucleus)
      {
        // Nucleus: the lever rule (exact to O(g^2), where Scheil and lever agree).
        if (lever_solid_fraction(alloy_, end) < g_nucleus)
        {
          set_lever_state(t, end);
          rates[t] = 0;
          break;
        }
        // Start the diffusion problem where the lever rule reaches the nucleus fraction.
        const double c_nucleus = c_0 / (1 - g_nucleus * (1 - k));
        const double t_nucleus = alloy_.melting_temperature + alloy_.liquidus_slope * c_nucleus;
        const double s         = start == end ? time : step * (start - t_nucleus) / (start - end);
        time                   = std::clamp(s, time, step);
        g                      = g_nucleus;
        std::fill(profile(t), profile(t) + n_cells, k * c_nucleus);
        previous_steps[t] = 0;
        // dg/dT of the lever rule times the cooling rate.
        rates[t] = c_0 / (c_nucleus * c_nucleus * (1 - k)) / alloy_.liquidus_slope * cooling;
        continue;
      }

      const double remaining = step - time;
      const double allowed   = grid.max_liquid_change * std::max(1 - g, liquid_floor);
      double h               = remaining;
      if (std::abs(rates[t]) * h > allowed)
        h = remaining / std::ceil(std::abs(rates[t]) * remaining / allowed);
      if (bdf2 && previous_steps[t] > 0)
        h = std::min(h, bdf2_growth * previous_steps[t]);
      internal::WedgeStepResult result;
      for (unsigned attempt = 0;; ++attempt)
      {
        const bool last    = h >= 0.999 * remaining;
        const double s     = last ? step : time + h;
        h                  = s - time;
        const double c_l   = micro::liquid_composition(alloy_, temperature_at(s));
        const bool history = bdf2 && previous_steps[t] > 0;
        internal::WedgeStep problem;
        problem.solid_fraction          = g;
        problem.profile                 = profile(t);
        problem.previous_solid_fraction = history ? previous_fractions[t] : 0.;
        problem.previous_profile =
            history ? previous_profiles.data() + std::size_t(t) * n_cells : nullptr;
        problem.previous_step         = previous_steps[t];
        problem.step                  = h;
        problem.liquid_composition    = c_l;
        problem.interface_composition = k * c_l;
        problem.nominal_composition   = c_0;
        problem.reduced_diffusivity   = alloy_.solid_diffusivity / (heights[t] * heights[t]);
        result                        = internal::solve_wedge_step(
            geometry, problem, g + rates[t] * h, trial_profile.data(), workspace);
        n_newton_iterations_ += result.iterations;
        const double change = result.solid_fraction - g;
        // Reject a sub-step that changed g far more than predicted (the rate changed).
        if (std::abs(change) > 1.5 * allowed && attempt < 20 && !result.complete)
        {
          rates[t] = change / h;
          h *= 0.8 * allowed / std::abs(change);
          continue;
        }
        rates[t] = change / h;
        time     = s;
        break;
      }
      ++n_substep;
      if (bdf2)
      {
        std::copy(
            profile(t), profile(t) + n_cells, previous_profiles.begin() + std::size_t(t) * n_cells);
        previous_fractions[t] = g;
        previous_steps[t]     = h;
      }
      std::copy(trial_profile.begin(), trial_profile.end(), profile(t));
      g = result.solid_fraction;
      if (result.complete)
      {
        // The liquid ran out inside the step: shift the profile to hold exactly
        // the triangle's solute (its shape is nearly flat in this lever limit).
        const double excess = mean_solid_composition(t) - c_0;
        for (unsigned i = 0; i < n_cells; ++i)
          profile(t)[i] -= excess;
        g = 1;
        flags[t] |= complete_flag;
        rates[t] = 0;
        break;
      }
      if (g < g_nucleus)
        set_lever_state(t, temperature_at(time)); // remelted back to a nucleus
    }
    n_substeps_ += n_substep;
    max_substeps_ = std::max(max_substeps_, n_substep);
  }
} // namespace hottear::micro
