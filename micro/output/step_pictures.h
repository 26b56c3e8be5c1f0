#pragma once

#include <micro/mechanics/network_system.h>
#include <micro/solid/solid_state.h>
#include <micro/topology/topology.h>

#include <array>
#include <string>
#include <vector>

namespace hottear::micro
{
  /**
   * One saved step of a loaded RVE, as plain references to what the
   * mechanics produced (none is copied; they must outlive the call that
   * takes the view). Independent of how the run is driven.
   */
  struct StepView
  {
    const Topology &topology;
    /** Solid fractions of the step (faces follow from them). */
    const SolidState &solid;
    /** Grain displacements and bridges of the step. */
    const NetworkState &state;
    /** Velocities, fluxes, forces, half-widths and pressures of the step. */
    const NetworkSolution &solution;
    /** Per channel: holds a pore (drawn empty, no flow); empty means no pores. */
    const std::vector<char> &pore;
  };

  /**
   * The inter-grain force a channel transmits, per unit depth (N/m):
   * F = (F_a - F_b)/2 from the forces F_a, F_b of grains a and b on the
   * liquid, and its normal part N = -F . n, positive in traction (the film
   * pulls the grains together), negative in compression.
   */
  struct ChannelForce
  {
    Point force   = Point::Zero();
    double normal = 0;
  };

  ChannelForce
  channel_force(const StepView &view, unsigned channel);

  /**
   * Flow along channel @p channel from its vertex i to j at its middle,
   * (U_i - U_j)/2 from the fluxes drawn from the two ends, m^2/s per unit
   * depth (zero for bridges and pores).
   */
  double
  channel_flow(const StepView &view, unsigned channel);

  /** The displaced centre line of channel @p channel, from vertex i to j (grain a's frame), m. */
  std::array<Point, 2>
  channel_centre_line(const StepView &view, unsigned channel);

  /**
   * Throws std::invalid_argument unless the state, solution and pore flags
   * of @p view have one value per grain, channel or vertex of its topology.
   */
  void
  check_step_view(const StepView &view);

  /** What a step picture shows and how (SI units for the scales; 0 = from this step's largest
   * value). */
  struct StepPictureOptions
  {
    /** Width of the initial RVE in pixels. */
    double width_px = 800;
    /** Space drawn around the initial RVE on every side, as a fraction of its width. */
    double margin_fraction = 0.03;
    bool draw_velocity     = true;
    bool draw_flow         = true;
    bool draw_forces       = true;
    /** Dashed initial outline of every grain's solid (the initial RVE is always dashed). */
    bool draw_initial_grains = false;
    /** Velocity drawn as an arrow of 0.8 D_av (mean nucleus spacing), m/s. */
    double velocity_scale = 0;
    /** Flux drawn at the widest flow line, m^2/s. */
    double flux_scale = 0;
    /** Force drawn at the widest force line, N/m. */
    double force_scale = 0;
    /** Widest flow and force line, pixels. */
    double max_line_px = 5;
    /** Caption line (step, strain, stress ...), drawn above the legend. */
    std::string caption;
  };

  /**
   * SVG of one step: the liquid (light blue) around the grains' solids at
   * their displaced positions, shaded by cluster (single grains grey),
   * bridges solid, pores empty (white with a dark rim), the initial RVE
   * outline dashed; over it the flow along every liquid channel (a teal line
   * of width proportional to |flux| with a triangle for its direction), the
   * force between the nuclei of every pair of grains with a liquid film (red
   * traction, blue compression, width proportional to |F|) and the grain
   * velocities (black arrows). A legend gives the length, velocity, flux and
   * force scales. Written atomically; throws InputError if it cannot be.
   */
  void
  write_step_svg(const StepView &view,
                 const std::string &file_name,
                 const StepPictureOptions &options = {});

} // namespace hottear::micro
