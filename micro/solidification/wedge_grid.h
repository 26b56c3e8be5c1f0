#pragma once

#include <vector>

namespace hottear::micro
{
  /** Time discretization of the solid diffusion in a triangle. */
  enum class DiffusionScheme
  {
    /** First order, L-stable. */
    backward_euler,
    /** Variable-step BDF2 (second order; backward Euler on the first step after a restart). */
    bdf2
  };

  /**
   * Discretization of the back-diffusion problem of one elementary
   * triangle: the front-fixed grid xi = r / x in [0, 1] and the sub-step
   * control (docs/solidification.md §3-4). Shared by every triangle of a
   * batch.
   */
  struct WedgeGrid
  {
    /** Finite volumes on [0, 1] (>= 2). Per-triangle memory is 8 or 16 bytes per cell. */
    unsigned n_cells = 20;
    /**
     * Width of the apex cell over width of the front cell (>= 1; 1 = uniform):
     * the widths form a geometric sequence, fine where the solid profile is
     * steep (at the front, late in solidification).
     */
    double grading = 30.;
    /** Time scheme of the solid diffusion. */
    DiffusionScheme time_scheme = DiffusionScheme::bdf2;
    /**
     * Sub-step control: the liquid fraction 1 - g may change by at most
     * this fraction of itself per sub-step (of max(1 - g, 1e-3) near
     * complete solidification), in (0, 1).
     */
    double max_liquid_change = 0.05;
    /**
     * Solid fraction of the nucleus: below it the triangle follows the lever
     * rule with a uniform solid (exact to O(g^2)); the diffusion problem starts
     * there. In (0, 0.1].
     */
    double nucleus_solid_fraction = 1e-4;
  };

  /** Throws InputError naming the first entry of @p grid outside its range. */
  void
  check_wedge_grid(const WedgeGrid &grid);

  namespace internal
  {
    /**
     * The cells of the front-fixed grid. Faces xi_0 = 0 < ... < xi_n = 1;
     * cell i has area weight W_i = xi_{i+1}^2 - xi_i^2 (sum 1: the solid
     * content of the triangle is g sum_i W_i c_i times its area) and its
     * node at the centroid (2/3) (xi_{i+1}^3 - xi_i^3) / W_i.
     */
    struct WedgeGeometry
    {
      explicit WedgeGeometry(const WedgeGrid &grid);

      unsigned n_cells = 0;
      /** n + 1 face positions. */
      std::vector<double> faces;
      /** n area weights W_i. */
      std::vector<double> weights;
      /** n node positions. */
      std::vector<double> nodes;
      /**
       * Node spacing across each face: nodes[f] - nodes[f - 1] for the inner
       * faces, 1 - nodes[n - 1] for the front face n; entry 0 unused.
       */
      std::vector<double> spacings;
      /** Per face: xi^2 / 2 (advection), xi / spacing (diffusion), xi spacing (Peclet number). */
      std::vector<double> half_squares, conductances, peclet_lengths;
    };

    /** One implicit step of the solid diffusion with the front position closed by solute balance.
     */
    struct WedgeStep
    {
      /** g and the cell concentrations at the start of the step. */
      double solid_fraction = 0;
      const double *profile = nullptr;
      /** The step before (BDF2 only): its start g, profile and length; nullptr = backward Euler. */
      double previous_solid_fraction = 0;
      const double *previous_profile = nullptr;
      double previous_step           = 0;
      /** Step length, s. */
      double step = 0;
      /** c_l at the end of the step (set by the temperature), wt%. */
      double liquid_composition = 0;
      /** k c_l at the end of the step, wt%. */
      double interface_composition = 0;
      /** c_0, wt%. */
      double nominal_composition = 0;
      /** D_s / H^2, 1/s. */
      double reduced_diffusivity = 0;
    };

    /** What solve_wedge_step found. */
    struct WedgeStepResult
    {
      /** g at the end of the step (1 if complete). */
      double solid_fraction = 0;
      /** The solid absorbed all solute before the liquid was used up (g = 1, no eutectic). */
      bool complete = false;
      /** Newton (or bisection) iterations. */
      unsigned iterations = 0;
      /** Solute balance residual g sum W c + c_l (1 - g) - c_0 at the solution, wt%. */
      double residual = 0;
    };

    /** Scratch arrays of solve_wedge_step (9 n doubles), reused from step to step. */
    struct WedgeWorkspace
    {
      /** The tridiagonal matrix, its derivative with respect to g, the right-hand side. */
      std::vector<double> lower, diagonal, upper, d_lower, d_diagonal, d_upper, rhs;
      /** Thomas factorization: eliminated upper diagonal and inverse pivots. */
      std::vector<double> factor, inverse_pivot;
      void
      resize(unsigned n);
    };

    /**
     * Solves one step: the finite-volume equations of the wedge
     * (docs/solidification.md §3-4) for the new profile, written to
     * @p new_profile, and the new g by a safeguarded Newton iteration on the
     * triangle's solute balance, to |residual| <= 1e-13 max(c_0, c_l) (a last
     * correction below 1e-5 of the step's change of g is applied linearly).
     * @p guess is the first Newton iterate. Throws std::runtime_error if the
     * iteration fails (not seen: bisection backs it up).
     */
    WedgeStepResult
    solve_wedge_step(const WedgeGeometry &geometry,
                     const WedgeStep &step,
                     double guess,
                     double *new_profile,
                     WedgeWorkspace &workspace);
  } // namespace internal
} // namespace hottear::micro
