#pragma once

#include <micro/base/binary_io.h>

#include <micro/solidification/alloy.h>
#include <micro/solidification/wedge_grid.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace hottear::micro
{
  /** How the solid of an elementary triangle exchanges solute (spec §2). */
  enum class SolidificationModel
  {
    /** No diffusion in the solid: g from T in closed form (c_l = c_0 (1 - g)^(k-1)). */
    scheil,
    /** Complete diffusion in the solid: g from T in closed form (c_l = c_0 / (1 - g (1 - k))). */
    lever,
    /** Finite solid diffusivity D_s: the wedge diffusion problem, per triangle. */
    back_diffusion
  };

  /**
   * The solidification of many elementary triangles (apex at the nucleus,
   * height H to the Voronoi edge) at one uniform temperature T(t), each
   * with its own solid, its completely mixed liquid and no solute exchange
   * with the others (spec granular-model.md §2; docs/solidification.md).
   * The interface of a triangle is parallel to its edge at x = H sqrt(g)
   * from the apex. The base length L_tot drops out: everything scales with
   * the width L_tot r / H, so a triangle is set by H alone.
   *
   * The triangles start fully liquid. advance() moves them to a new
   * temperature over a time step, linear in time in between; each triangle
   * sub-steps internally so that its liquid fraction 1 - g changes by at
   * most WedgeGrid::max_liquid_change of itself per sub-step. At T_E the
   * remaining liquid of every triangle turns eutectic (g = 1) and the
   * triangles stop evolving.
   *
   * Memory per triangle: 57 bytes plus 8 (backward Euler) or 16 (BDF2)
   * bytes per cell with back-diffusion, contiguous over the batch. Not
   * thread-safe (one scratch workspace per batch).
   */
  class WedgeSolidificationBatch
  {
  public:
    /**
     * Triangles of heights @p heights (metres, > 0), fully liquid at
     * @p initial_temperature (K, at or above the liquidus; NaN = the
     * liquidus). Throws InputError for a bad alloy, grid, height or
     * temperature.
     */
    WedgeSolidificationBatch(std::vector<double> heights,
                             const AlloyParameters &alloy,
                             SolidificationModel model  = SolidificationModel::back_diffusion,
                             const WedgeGrid &grid      = {},
                             double initial_temperature = std::numeric_limits<double>::quiet_NaN());

    /**
     * Advances every triangle over @p time_step (s, > 0) to @p temperature
     * (K); the temperature varies linearly over the step. Heating remelts
     * (above the liquidus the triangles are liquid again), except that a
     * back-diffusion triangle that became fully solid stays solid. Once
     * T_E is reached nothing changes any more.
     */
    void
    advance(double temperature, double time_step);

    unsigned
    n_triangles() const
    {
      return static_cast<unsigned>(heights.size());
    }
    SolidificationModel
    model() const
    {
      return model_;
    }
    const AlloyParameters &
    alloy() const
    {
      return alloy_;
    }
    /** The current temperature, K. */
    double
    temperature() const
    {
      return temperature_;
    }
    /** T has reached T_E: every triangle is solid (part of it eutectic). */
    bool
    eutectic_reached() const
    {
      return eutectic_;
    }
    /**
     * Liquid composition c_l of every triangle that still holds liquid, wt%:
     * c_0 above the liquidus, (T - T_m) / m below, c_E once eutectic.
     */
    double
    liquid_composition() const;

    /** Height H of triangle @p t, metres. */
    double
    height(const unsigned t) const
    {
      return heights[t];
    }
    /** Solid fraction g = (x / H)^2 of triangle @p t (1 once eutectic or fully solid). */
    double
    solid_fraction(const unsigned t) const
    {
      return solid_fractions_[t];
    }
    /** Solid fractions of all triangles, in construction order. */
    const std::vector<double> &
    solid_fractions() const
    {
      return solid_fractions_;
    }
    /** Front position x = H sqrt(g) from the apex, metres. */
    double
    front_position(unsigned t) const;
    /** Film half-width H - x = H (1 - sqrt g), metres. */
    double
    half_width(unsigned t) const;
    /**
     * Mean interface speed v* = dx/dt over the last advance() (change of x
     * over the step length, so that its integral is exact), m/s; includes
     * the jump to x = H when the eutectic is reached in that step.
     */
    double
    front_speed(const unsigned t) const
    {
      return front_speeds_[t];
    }
    /** Mean solute concentration of the primary solid, wt% (k c_0 before any solid forms). */
    double
    mean_solid_composition(unsigned t) const;
    /**
     * Total solute of triangle @p t over its area (solid + liquid, or
     * primary + eutectic), wt%: c_0 to rounding and the balance tolerance.
     */
    double
    total_solute(unsigned t) const;
    /** Fraction of triangle @p t that solidified as eutectic (0 before T_E). */
    double
    eutectic_fraction(const unsigned t) const
    {
      return eutectic_fractions_[t];
    }
    /** The solid of triangle @p t absorbed all solute above T_E (lever-like, g = 1). */
    bool
    fully_solid(const unsigned t) const
    {
      return flags[t] & complete_flag;
    }
    /**
     * Cell concentrations of the primary solid of triangle @p t (back-diffusion
     * only; empty otherwise), wt%, at the nodes cell_nodes() of xi = r / x.
     */
    std::vector<double>
    solid_profile(unsigned t) const;
    /** Node positions xi of the cells of solid_profile() (back-diffusion only). */
    const std::vector<double> &
    cell_nodes() const
    {
      return geometry.nodes;
    }

    /** Sub-steps taken by all triangles in the last advance(). */
    std::uint64_t
    n_substeps() const
    {
      return n_substeps_;
    }
    /** Largest number of sub-steps of one triangle in the last advance(). */
    unsigned
    max_substeps() const
    {
      return max_substeps_;
    }
    /** Newton iterations of all triangles in the last advance(). */
    std::uint64_t
    n_newton_iterations() const
    {
      return n_newton_iterations_;
    }
    /** Bytes of state stored per triangle. */
    std::size_t
    bytes_per_triangle() const;

    /** Appends everything advance() changes (checkpoints; solidification_state_io.cc). */
    void
    write_state(BinaryWriter &out) const;
    /** Reads what write_state() wrote for a batch built with the same heights and parameters. */
    void
    read_state(BinaryReader &in);

  private:
    static constexpr std::uint8_t complete_flag = 1;

    /** Advances triangle @p t over [0, @p step] from T @p start to @p end (no eutectic inside). */
    void
    advance_triangle(unsigned t, double start, double end, double step);
    /** Lever-rule state of a nucleus (or liquid) at temperature @p temperature. */
    void
    set_lever_state(unsigned t, double temperature);
    /** g of the closed-form models at @p temperature. */
    double
    closed_form_fraction(double temperature) const;
    double *
    profile(const unsigned t)
    {
      return profiles.data() + std::size_t(t) * geometry.n_cells;
    }
    const double *
    profile(const unsigned t) const
    {
      return profiles.data() + std::size_t(t) * geometry.n_cells;
    }

    AlloyParameters alloy_;
    SolidificationModel model_;
    WedgeGrid grid;
    internal::WedgeGeometry geometry;

    double temperature_;
    bool eutectic_ = false;

    // Per triangle (structure of arrays).
    std::vector<double> heights;
    std::vector<double> solid_fractions_;
    std::vector<double> front_speeds_;
    std::vector<double> eutectic_fractions_;
    /** dg/dt of the last sub-step: predicts the next sub-step. */
    std::vector<double> rates;
    /** BDF2 history: g at the start and length of the last sub-step (0 = none). */
    std::vector<double> previous_fractions;
    std::vector<double> previous_steps;
    std::vector<std::uint8_t> flags;
    /** n_cells concentrations per triangle, and the previous ones for BDF2. */
    std::vector<double> profiles;
    std::vector<double> previous_profiles;

    // Scratch.
    internal::WedgeWorkspace workspace;
    std::vector<double> trial_profile;

    std::uint64_t n_substeps_          = 0;
    std::uint64_t n_newton_iterations_ = 0;
    unsigned max_substeps_             = 0;
  };

  /**
   * One elementary triangle of height H: a WedgeSolidificationBatch of one,
   * with the same meaning for every accessor.
   */
  class WedgeSolidification
  {
  public:
    WedgeSolidification(const double height,
                        const AlloyParameters &alloy,
                        const SolidificationModel model  = SolidificationModel::back_diffusion,
                        const WedgeGrid &grid            = {},
                        const double initial_temperature = std::numeric_limits<double>::quiet_NaN())
        : batch({ height }, alloy, model, grid, initial_temperature)
    {
    }

    /** See WedgeSolidificationBatch::advance. */
    void
    advance(const double temperature, const double time_step)
    {
      batch.advance(temperature, time_step);
    }
    double
    temperature() const
    {
      return batch.temperature();
    }
    double
    solid_fraction() const
    {
      return batch.solid_fraction(0);
    }
    double
    front_position() const
    {
      return batch.front_position(0);
    }
    double
    half_width() const
    {
      return batch.half_width(0);
    }
    double
    front_speed() const
    {
      return batch.front_speed(0);
    }
    double
    liquid_composition() const
    {
      return batch.liquid_composition();
    }
    double
    mean_solid_composition() const
    {
      return batch.mean_solid_composition(0);
    }
    double
    total_solute() const
    {
      return batch.total_solute(0);
    }
    double
    eutectic_fraction() const
    {
      return batch.eutectic_fraction(0);
    }
    bool
    eutectic_reached() const
    {
      return batch.eutectic_reached();
    }
    bool
    fully_solid() const
    {
      return batch.fully_solid(0);
    }
    std::vector<double>
    solid_profile() const
    {
      return batch.solid_profile(0);
    }
    const std::vector<double> &
    cell_nodes() const
    {
      return batch.cell_nodes();
    }
    unsigned
    n_substeps() const
    {
      return batch.max_substeps();
    }

  private:
    WedgeSolidificationBatch batch;
  };
} // namespace hottear::micro
