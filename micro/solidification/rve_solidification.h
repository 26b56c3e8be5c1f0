#pragma once

#include <micro/coalescence/coalescence.h>
#include <micro/solid/solid_state.h>
#include <micro/solidification/alloy.h>
#include <micro/solidification/corner_rounding.h>
#include <micro/solidification/wedge_solidification.h>
#include <micro/topology/topology.h>

#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace hottear::micro
{
  /**
   * The temperature T(t) of an RVE (uniform over it, spec section 2): a
   * constant rate from a start temperature, or a piecewise linear table
   * (held at its last value after its end). Callers that drive an RVE step
   * by step (the coupling) push temperatures into RveSolidification
   * directly instead.
   */
  class TemperatureHistory
  {
  public:
    /** T = @p start + @p rate t (K, K/s). */
    static TemperatureHistory
    constant_rate(double start, double rate);

    /**
     * Linear between the (time s, temperature K) points, times strictly
     * increasing from 0. Throws InputError naming the first bad point.
     */
    static TemperatureHistory
    table(std::vector<std::pair<double, double>> points);

    double
    temperature(double time) const;

  private:
    std::vector<std::pair<double, double>> points;
    double rate = 0;
  };

  struct RveSolidificationParameters
  {
    AlloyParameters alloy;
    SolidificationModel model = SolidificationModel::back_diffusion;
    WedgeGrid grid;
    CoalescenceParameters coalescence;
    /** Gibbs-Thomson rounding of the grain corners (off by default: docs/theory.md section 8). */
    CornerRoundingParameters corners;
  };

  /**
   * The solidification of a whole RVE: every elementary triangle follows the
   * wedge model at the RVE's temperature (one solution per channel, shared
   * by its two mirror triangles, and one per boundary face), and films that
   * reach the coalescence distance close by the Rappaz-Jacot-Boettinger
   * rule: attractive boundaries bridge at once; repulsive ones are held at
   * h = d/2 until the temperature has fallen a further Delta T_b. Bridges are
   * permanent. The state is driven by advance(T, dt), so a caller can push
   * any temperature history (the coupling's macro history).
   */
  class RveSolidification
  {
  public:
    /** Fully liquid at @p initial_temperature (NaN: the liquidus). Throws InputError for bad parameters. */
    RveSolidification(const Topology &topology,
                      const RveSolidificationParameters &parameters,
                      double initial_temperature = std::numeric_limits<double>::quiet_NaN());

    /** Advances every triangle over @p time_step (s) to @p temperature (K), then applies coalescence. */
    void
    advance(double temperature, double time_step);

    /**
     * The same for a deforming RVE: channel c's film is H(1 - sqrt g) +
     * @p opening[c] wide (the mechanical opening, m, from
     * mechanical_openings()), and the coalescence rule applies to that
     * total: a film reaches d/2 when it lies within d/2 (1 + @p tolerance);
     * a held film's solid stops where the total is d/2 (and never melts
     * back when the grains press it further).
     */
    void
    advance(double temperature,
            double time_step,
            const std::vector<double> &opening,
            double tolerance);

    double
    temperature() const
    {
      return triangles.temperature();
    }
    double
    time() const
    {
      return time_;
    }
    /**
     * Solid fraction of every triangle (films held at d/2 are capped there)
     * and, with corner rounding, the corner radius r_c of every vertex at
     * the current temperature.
     */
    const SolidState &
    solid_state() const
    {
      return state;
    }
    /** Per channel: closed into a solid bridge. */
    const std::vector<char> &
    bridged() const
    {
      return bridged_;
    }
    /** Per channel: temperature at which its film reached d/2 (NaN while open), K. */
    const std::vector<double> &
    closure_temperature() const
    {
      return closure_temperature_;
    }
    unsigned
    n_bridges() const;
    /** Per channel: shrinkage velocity beta v* of its faces over the last step (0 for bridges), m/s. */
    std::vector<double>
    shrinkage_velocities() const;
    /** Mean solid fraction of the RVE (triangle areas as weights, less the rounded corners). */
    double
    solid_fraction() const;
    bool
    eutectic_reached() const
    {
      return triangles.eutectic_reached();
    }
    const RveSolidificationParameters &
    parameters() const
    {
      return parameters_;
    }
    const Topology &
    network() const
    {
      return *topology;
    }

    /** Appends everything advance() changes (checkpoints; solidification_state_io.cc). */
    void
    write_state(BinaryWriter &out) const;
    /** Reads what write_state() wrote for an RVE built on the same topology and parameters. */
    void
    read_state(BinaryReader &in);

  private:
    const Topology *topology;
    RveSolidificationParameters parameters_;
    /** Per boundary face: its triangle in the batch (invalid_index for H = 0). Before the batch: it fills it. */
    std::vector<unsigned> face_triangle;
    /** Channels first, then boundary faces with H > 0. */
    WedgeSolidificationBatch triangles;
    std::vector<double> misorientation_;
    SolidState state;
    std::vector<char> bridged_;
    std::vector<double> closure_temperature_;
    double time_ = 0;
    /** solid_fraction of the current state. */
    double solid_fraction_ = 0;
  };

  /** One row of solidification.csv. */
  struct SolidificationRecord
  {
    double time = 0, temperature = 0, solid_fraction = 0;
    unsigned n_bridges = 0;
    PercolationStatistics percolation;
    /** Permeability along the path (NaN when not asked for), m^2. */
    double K_xx = std::numeric_limits<double>::quiet_NaN(), K_yy = std::numeric_limits<double>::quiet_NaN();
  };

  struct CoolingParameters
  {
    /** Cooling rate dT/dt, K/s (< 0). */
    double cooling_rate = -1;
    /** Stop when the RVE's mean solid fraction reaches this (located to 1e-6 within the last step). */
    double target_solid_fraction = 0.92;
    /** Temperature change per step of the driver, K (> 0). */
    double temperature_step = 1;
    /** Box sides that feed the liquid, for the isolated-channel statistics (bits side_bit). */
    unsigned feeding_sides = 0xF;
  };

  struct CoolingResult
  {
    std::vector<SolidificationRecord> history;
    /** The target was reached to 1e-6 (false: the eutectic came first and jumped past it). */
    bool reached = false;
    /** Solid fraction at which 1 % of the liquid channels are isolated (NaN if never), interpolated. */
    double gs_1pct_isolated = std::numeric_limits<double>::quiet_NaN();
    double wall_seconds = 0;
  };

  /**
   * Cools @p rve at a constant rate until its solid fraction reaches the
   * target (or the eutectic), recording after every step; @p on_record can
   * add to a record (e.g. a permeability) and sees every one.
   */
  CoolingResult
  cool_to_solid_fraction(RveSolidification &rve,
                         const CoolingParameters &cooling,
                         const std::function<void(SolidificationRecord &)> &on_record = {});
} // namespace hottear::micro
