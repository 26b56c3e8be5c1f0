#include <micro/base/exceptions.h>
#include <micro/base/format.h>
#include <micro/solidification/wedge_grid.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace hottear::micro
{
  void
  check_wedge_grid(const WedgeGrid &grid)
  {
    if (grid.n_cells < 2 || grid.n_cells > 10000)
      throw InputError("Cells = " + std::to_string(grid.n_cells) +
                       ": the wedge grid needs between 2 and 10000 cells.");
    if (!(grid.grading >= 1 && grid.grading <= 1e6))
      throw InputError("Grading = " + format_number(grid.grading) +
                       ": it must lie in [1, 1e6] (1 = uniform cells).");
    if (!(grid.max_liquid_change > 0 && grid.max_liquid_change < 1))
      throw InputError("Maximum liquid change = " + format_number(grid.max_liquid_change) +
                       ": it must lie in (0, 1).");
    if (!(grid.nucleus_solid_fraction > 0 && grid.nucleus_solid_fraction <= 0.1))
      throw InputError("Nucleus solid fraction = " + format_number(grid.nucleus_solid_fraction) +
                       ": it must lie in (0, 0.1].");
  }

  namespace internal
  {
    WedgeGeometry::WedgeGeometry(const WedgeGrid &grid)
        : n_cells(grid.n_cells), faces(grid.n_cells + 1), weights(grid.n_cells),
          nodes(grid.n_cells), spacings(grid.n_cells + 1, 0.)
    {
      check_wedge_grid(grid);
      const unsigned n = n_cells;
      // Widths w_j = w_0 r^j from the apex (j = 0) to the front, r^(n-1) = 1 / grading.
      const double r  = std::pow(grid.grading, -1. / (n - 1));
      const double w0 = grid.grading == 1 ? 1. / n : (1 - r) / (1 - std::pow(r, n));
      faces[0]        = 0;
      double w        = w0;
      for (unsigned j = 0; j < n; ++j, w *= r)
        faces[j + 1] = faces[j] + w;
      faces[n] = 1;
      for (unsigned i = 0; i < n; ++i)
      {
        const double a = faces[i], b = faces[i + 1];
        weights[i] = b * b - a * a;
        nodes[i]   = (2. / 3.) * (b * b * b - a * a * a) / weights[i];
      }
      for (unsigned f = 1; f < n; ++f)
        spacings[f] = nodes[f] - nodes[f - 1];
      spacings[n] = 1 - nodes[n - 1];
      half_squares.assign(n + 1, 0.);
      conductances.assign(n + 1, 0.);
      peclet_lengths.assign(n + 1, 0.);
      for (unsigned f = 1; f <= n; ++f)
      {
        half_squares[f]   = 0.5 * faces[f] * faces[f];
        conductances[f]   = faces[f] / spacings[f];
        peclet_lengths[f] = faces[f] * spacings[f];
      }
    }

    void
    WedgeWorkspace::resize(const unsigned n)
    {
      for (auto *v : { &lower,
                       &diagonal,
                       &upper,
                       &d_lower,
                       &d_diagonal,
                       &d_upper,
                       &rhs,
                       &factor,
                       &inverse_pivot })
        v->resize(n);
    }

    namespace
    {
      /**
       * Face flux F = a c + d Delta dc/dxi between a left and a right node
       * (d = D xi / Delta >= 0): F = alpha c_right - beta c_left, beta = alpha - a.
       * The exponentially fitted weight alpha = d B(z), B(z) = z / (e^z - 1),
       * z = -a / d (the face Peclet number, passed in), is exact for constant
       * coefficients; B(z) = A(|z|) + max(-z, 0) with A(p) = p / (e^p - 1),
       * and Patankar's power law A(p) ~ max(0, 1 - p / 10)^5 replaces the
       * exponential (within 2.5 % of it, same Taylor expansion to first order
       * -- so second order where diffusion dominates -- and upwind from the
       * right when a > 0 as d -> 0). Returns alpha and d alpha / d a.
       */
      void
      face_coefficient(
          const double a, const double d, const double z, double &alpha, double &d_alpha)
      {
        if (!(d > 0))
        {
          alpha   = a > 0 ? a : 0.;
          d_alpha = a > 0 ? 1. : 0.;
          return;
        }
        const double p = std::abs(z), q = std::max(0., 1 - 0.1 * p);
        const double q2 = q * q, q4 = q2 * q2;
        // alpha = d A(|z|) + max(a, 0); d alpha / da = -A'(|z|) sign(z) + [a > 0].
        alpha   = d * q4 * q + (a > 0 ? a : 0.);
        d_alpha = (z > 0 ? 0.5 : -0.5) * q4 + (a > 0 ? 1. : 0.);
      }

      /*
       * Twisted ("burn at both ends") factorization of the tridiagonal
       * matrix: Gaussian elimination from the top for rows < m = n / 2 and from
       * the bottom for rows > m, meeting at row m. The two dependency chains
       * (each with a division per row) are independent, so the processor runs
       * them side by side: half the latency of one Thomas sweep. The matrix is
       * column diagonally dominant (an M-matrix), and so is its reversal: no
       * pivoting needed. Rows < m keep factor_i = upper_i / pivot_i (top
       * chain), rows > m factor_i = lower_i / pivot_i (bottom chain).
       */

      /** Solves for the right-hand side in @p x (in place) with the factorization in @p w. */
      void
      twisted_solve(const WedgeWorkspace &w, const unsigned n, double *x)
      {
        const unsigned m = n / 2;
        double top = 0, bottom = 0;
        for (unsigned i = 0, j = n - 1; i < m; ++i, --j)
        {
          x[i] = top = (x[i] - w.lower[i] * top) * w.inverse_pivot[i];
          if (j > m)
            x[j] = bottom = (x[j] - w.upper[j] * bottom) * w.inverse_pivot[j];
        }
        const double from_top    = m > 0 ? w.lower[m] * x[m - 1] : 0.;
        const double from_bottom = m + 1 < n ? w.upper[m] * x[m + 1] : 0.;
        x[m]                     = (x[m] - from_top - from_bottom) * w.inverse_pivot[m];
        double up = x[m], down = x[m];
        for (unsigned i = m, j = m + 1; i > 0 || j < n; ++j)
        {
          if (i > 0)
          {
            --i;
            x[i] = up = x[i] - w.factor[i] * up;
          }
          if (j < n)
            x[j] = down = x[j] - w.factor[j] * down;
        }
      }

      /** Factorizes the tridiagonal matrix in @p w and solves it for w.rhs into @p x. */
      void
      factor_and_solve(WedgeWorkspace &w, const unsigned n, double *x)
      {
        const unsigned m = n / 2;
        double top = 0, bottom = 0;
        for (unsigned i = 0, j = n - 1; i < m; ++i, --j)
        {
          const double p = w.diagonal[i] - w.lower[i] * top;
          assert(p > 0);
          w.inverse_pivot[i] = 1 / p;
          w.factor[i] = top = w.upper[i] * w.inverse_pivot[i];
          if (j > m)
          {
            const double q = w.diagonal[j] - w.upper[j] * bottom;
            assert(q > 0);
            w.inverse_pivot[j] = 1 / q;
            w.factor[j] = bottom = w.lower[j] * w.inverse_pivot[j];
          }
        }
        const double p = w.diagonal[m] - (m > 0 ? w.lower[m] * w.factor[m - 1] : 0.) -
                         (m + 1 < n ? w.upper[m] * w.factor[m + 1] : 0.);
        assert(p > 0);
        w.inverse_pivot[m] = 1 / p;
        std::copy(w.rhs.begin(), w.rhs.begin() + n, x);
        twisted_solve(w, n, x);
      }

      /** Solves again with the factorization left by factor_and_solve, in place in @p x. */
      void
      solve_again(const WedgeWorkspace &w, const unsigned n, double *x)
      {
        twisted_solve(w, n, x);
      }
    } // namespace

    WedgeStepResult
    solve_wedge_step(const WedgeGeometry &geometry,
                     const WedgeStep &step,
                     const double guess,
                     double *const profile,
                     WedgeWorkspace &w)
    {
      const unsigned n = geometry.n_cells;
      if (w.diagonal.size() != n)
        w.resize(n);
      // BDF coefficients: d(y)/dt ~ (q0 y_{n+1} - q1 y_n + q2 y_{n-1}) / dt.
      double q0 = 1, q1 = 1, q2 = 0;
      if (step.previous_profile)
      {
        const double omega = step.step / step.previous_step;
        q0                 = (1 + 2 * omega) / (1 + omega);
        q1                 = 1 + omega;
        q2                 = omega * omega / (1 + omega);
      }
      const double dt = step.step, g_n = step.solid_fraction, g_nm1 = step.previous_solid_fraction;
      const double D = step.reduced_diffusivity, c_star = step.interface_composition;
      const double c_l = step.liquid_composition, c_0 = step.nominal_composition;

      // Assembles A(g), dA/dg, b(g) and returns db_{n-1}/dg (b depends on g only there).
      auto assemble = [&](const double g)
      {
        const double g_dot = (q0 * g - q1 * g_n + q2 * g_nm1) / dt, d_g_dot = q0 / dt;
        // Face Peclet numbers z = -a / d = -(g_dot / 2 D) xi spacing.
        const double peclet = D > 0 ? -0.5 * g_dot / D : 0.;
        double alpha_left = 0, beta_left = 0, d_alpha_left = 0, d_beta_left = 0, d_rhs = 0;
        for (unsigned i = 0; i < n; ++i)
        {
          const double half_square = geometry.half_squares[i + 1];
          const double a = g_dot * half_square, da = d_g_dot * half_square;
          double alpha, d_alpha_da;
          face_coefficient(a,
                           D * geometry.conductances[i + 1],
                           peclet * geometry.peclet_lengths[i + 1],
                           alpha,
                           d_alpha_da);
          const double beta = alpha - a, d_alpha = d_alpha_da * da, d_beta = d_alpha - da;
          const double volume = 0.5 * geometry.weights[i];
          w.diagonal[i]       = q0 * g * volume / dt + beta + alpha_left;
          w.d_diagonal[i]     = q0 * volume / dt + d_beta + d_alpha_left;
          w.lower[i]          = -beta_left;
          w.d_lower[i]        = -d_beta_left;
          double history      = q1 * g_n * step.profile[i];
          if (step.previous_profile)
            history -= q2 * g_nm1 * step.previous_profile[i];
          w.rhs[i] = history * volume / dt;
          if (i + 1 < n)
          {
            w.upper[i]   = -alpha;
            w.d_upper[i] = -d_alpha;
          }
          else
          {
            // The front face: c = k c_l there (Dirichlet).
            w.upper[i] = w.d_upper[i] = 0;
            w.rhs[i] += alpha * c_star;
            d_rhs = d_alpha * c_star;
          }
          alpha_left   = alpha;
          beta_left    = beta;
          d_alpha_left = d_alpha;
          d_beta_left  = d_beta;
        }
        return d_rhs;
      };

      const double tolerance = 1e-13 * std::max(c_0, c_l);
      WedgeStepResult result;
      double lower_bound = 0, upper_bound = 1;
      bool upper_tried = false;
      double g         = std::clamp(guess, 1e-12, 1.);
      for (unsigned iteration = 1;; ++iteration)
      {
        if (iteration > 200)
          throw std::runtime_error(
              "solve_wedge_step: the solute balance did not converge (g = " + format_number(g) +
              ", residual " + format_number(result.residual) + " wt%)");
        result.iterations  = iteration;
        const double d_rhs = assemble(g);
        factor_and_solve(w, n, profile);
        double mean = 0;
        for (unsigned i = 0; i < n; ++i)
          mean += geometry.weights[i] * profile[i];
        const double residual = g * mean + c_l * (1 - g) - c_0;
        result.solid_fraction = g;
        result.residual       = residual;
        if (std::abs(residual) <= tolerance)
          return result;
        if (g == 1 && residual > 0)
        {
          // Even a fully solid triangle holds less solute than the liquid would
          // need to keep: diffusion has homogenized the solid (lever limit).
          result.complete = true;
          return result;
        }
        (residual > 0 ? lower_bound : upper_bound) = g;
        upper_tried |= g == 1;
        if (upper_bound - lower_bound <= 4e-16)
          return result;
        // d residual / dg = mean + g sum W dc/dg - c_l with A dc/dg = db/dg - (dA/dg) c.
        double *dc = w.rhs.data();
        for (unsigned i = 0; i < n; ++i)
        {
          double r = -w.d_diagonal[i] * profile[i];
          if (i > 0)
            r -= w.d_lower[i] * profile[i - 1];
          if (i + 1 < n)
            r -= w.d_upper[i] * profile[i + 1];
          dc[i] = r;
        }
        dc[n - 1] += d_rhs;
        solve_again(w, n, dc);
        double d_mean = 0;
        for (unsigned i = 0; i < n; ++i)
          d_mean += geometry.weights[i] * dc[i];
        const double slope = mean + g * d_mean - c_l;
        double next        = g - residual / slope;
        // A last Newton correction this small is applied to the profile
        // linearly (c + dg dc/dg): its balance residual is dg^2 sum W dc/dg,
        // and the finite-volume equations hold to O((dg / (g - g_n))^2) c, 1e-10 c.
        const double correction = next - g;
        if (slope < 0 && next > lower_bound && next < upper_bound &&
            std::abs(correction) <= 1e-5 * std::abs(g - g_n))
        {
          const double linear_residual = correction * correction * d_mean;
          if (std::abs(linear_residual) <= tolerance)
          {
            for (unsigned i = 0; i < n; ++i)
              profile[i] += correction * dc[i];
            result.solid_fraction = next;
            result.residual       = linear_residual;
            return result;
          }
        }
        if (!(slope < 0))
          next = 0.5 * (lower_bound + upper_bound);
        else if (next >= upper_bound)
          next = upper_bound == 1 && !upper_tried ? 1. : 0.5 * (g + upper_bound);
        else if (next <= lower_bound)
          next = 0.5 * (g + lower_bound);
        g = next;
      }
    }
  } // namespace internal
} // namespace hottear::micro
