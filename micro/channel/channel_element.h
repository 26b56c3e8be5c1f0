#pragma once

#include <Eigen/Core>

namespace hottear::micro
{
  /** Liquid and pipe data of the channel element (spec granular-model.md section 3). */
  struct ChannelMaterial
  {
    /** Liquid viscosity mu, Pa s (Al-Cu: 1.5e-3). */
    double viscosity = 1.5e-3;
    /** Radius r_p of the 3-D "pipe" at the channel ends, m (0: films only). */
    double pipe_radius = 0;
    /** Mean grain diameter D_av, m: one pipe per D_av of depth. */
    double mean_grain_diameter = 100e-6;
    /**
     * Overlap below which the faces no longer face each other, as a fraction
     * of the interface length L: then C2 = C3 = 0 and C1 is taken at this
     * overlap (the L_c -> 0 rule, docs/theory.md).
     */
    double minimum_overlap = 1e-3;
  };

  /**
   * Overlap geometry of a channel after the relative tangential displacement
   * delta_t of grain b with respect to grain a (spec section 3), metres.
   */
  struct ChannelOverlap
  {
    double L    = 0; ///< interface length (the longer face)
    double L_c  = 0; ///< overlap L - |delta_t| (>= 0)
    double L_ia = 0, L_ja = 0, L_ib = 0, L_jb = 0;
    /** Face lengths of grains a and b (L_ia + L_ja, L_ib + L_jb). */
    double L_a = 0, L_b = 0;
  };

  /** L_c = L - |d|, L_ja = L/2 - d/2, L_ia = L - L_ja, L_jb = L/2 + d/2, L_ib = L - L_jb. */
  ChannelOverlap
  channel_overlap(double interface_length, double delta_t);

  /**
   * Where a solid face lies along its channel: the interval [begin, end]
   * of its projection on the tangent t, measured from vertex i, metres.
   */
  struct FaceExtent
  {
    double begin = 0, end = 0;
    double
    length() const
    {
      return end - begin;
    }
  };

  /**
   * The overlap of faces that need not be equal or centred (non-uniform
   * solid fractions): face b shifted by delta_t along t; L_c is the length
   * of the intersection, the channel centre its middle, and each face is
   * split there into its parts towards i and j. Equal centred faces give
   * channel_overlap(L, delta_t).
   */
  ChannelOverlap
  channel_overlap(const FaceExtent &a, const FaceExtent &b, double delta_t);

  /** The three channel coefficients (SI units). */
  struct ChannelCoefficients
  {
    /** Film + pipe conductance 2h^3/(3 mu L_c) + pi r_p^4/(8 mu D_av L_c), m^3/(Pa s) per m. */
    double C1 = 0;
    /** Squeeze-film resistance mu (L_c / 2h)^3, Pa s. */
    double C2 = 0;
    /** Shear resistance mu L_c / (2h), Pa s. */
    double C3 = 0;
  };

  /**
   * C1, C2, C3 of a channel of half-width @p h and overlap @p overlap. Below
   * the minimum overlap the faces do not face each other: no normal or shear
   * resistance, and the ends connect through the film and pipe of the
   * minimum overlap.
   */
  ChannelCoefficients
  channel_coefficients(double h, const ChannelOverlap &overlap, const ChannelMaterial &material);

  /**
   * The 6x6 element matrix E = S + A of spec section 3: W = E U with
   * U = (P_i, P_j, V_a^n, V_b^n, V_a^t, V_b^t) and W = (U_i, U_j, F_a^n,
   * F_b^n, F_a^t, F_b^t) (fluxes drawn from the end vertices, forces of the
   * grains on the liquid), in the channel's local frame.
   */
  Eigen::Matrix<double, 6, 6>
  channel_matrix(double h, const ChannelOverlap &overlap, const ChannelCoefficients &c);
} // namespace hottear::micro
