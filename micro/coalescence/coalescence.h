#pragma once

#include <micro/topology/topology.h>

#include <vector>

namespace hottear::micro
{
  /**
   * Grain-boundary data of the Rappaz-Jacot-Boettinger coalescence rule
   * (spec granular-model.md section 2): a film closing to d/2 bridges at once
   * when its boundary is attractive (gamma_gb < 2 gamma_sl) and only after a
   * further undercooling Delta T_b = (gamma_gb - 2 gamma_sl) / (Delta S_f delta)
   * when it is repulsive. Sources and choices: docs/theory.md.
   */
  struct CoalescenceParameters
  {
    /** Interaction distance d: films close at half-width d/2, m. */
    double coalescence_distance = 5e-9;
    /** Thickness delta of the liquid layer in Delta T_b, m (of the order of d). */
    double boundary_thickness = 5e-9;
    /** Energy of high-angle grain boundaries gamma_gb,max, J/m^2 (Al: 0.324, Murr 1975). */
    double high_angle_energy = 0.324;
    /** Read-Shockley cut-off angle theta_c, radians (15 degrees). */
    double cutoff_angle = 0.2617993877991494;
    /** Solid-liquid interfacial energy gamma_sl, J/m^2. */
    double solid_liquid_energy = 0.16;
    /** Entropy of fusion per unit volume Delta S_f, J/(m^3 K). */
    double entropy_of_fusion = 1.1e6;
  };

  /**
   * Misorientation of two grains whose orientations are angles with the
   * six-fold symmetry of the 2-D model (period pi/3): the smallest rotation
   * between them, in [0, pi/6].
   */
  double
  misorientation(double theta_a, double theta_b);

  /**
   * Grain-boundary energy of misorientation @p theta (radians), Read-Shockley
   * gamma_max (t)(1 - ln t) with t = theta/theta_c up to the cut-off, gamma_max
   * above; zero for theta = 0.
   */
  double
  grain_boundary_energy(double theta, const CoalescenceParameters &p);

  /** gamma_gb < 2 gamma_sl: the boundary bridges as soon as the film reaches d/2. */
  bool
  is_attractive(double theta, const CoalescenceParameters &p);

  /**
   * Further undercooling Delta T_b = (gamma_gb - 2 gamma_sl) / (Delta S_f delta)
   * a repulsive boundary needs after its film reached d/2, K (0 if attractive).
   */
  double
  bridging_undercooling(double theta, const CoalescenceParameters &p);

  /** Throws InputError naming the first parameter that makes no sense. */
  void
  check_coalescence(const CoalescenceParameters &p);

  /** Connectivity of the solid (clusters) and of the liquid (isolated channels) of a network. */
  struct PercolationStatistics
  {
    unsigned n_clusters = 0;
    /** Grains in the largest cluster / all grains. */
    double largest_cluster_fraction = 0;
    unsigned n_liquid_channels = 0;
    /** Liquid channels whose connected liquid network reaches no feeding boundary. */
    unsigned n_isolated_channels = 0;
    /** n_isolated_channels / n_liquid_channels (0 without liquid channels). */
    double isolated_channel_fraction = 0;
  };

  /**
   * Clusters (grains joined by bridged channels) and isolated liquid: the
   * liquid network is the graph of vertices joined by liquid (not bridged)
   * channels. For box RVEs a component is fed when one of its vertices lies
   * on a side of @p feeding_sides (bits side_bit(Side); default all four);
   * for periodic RVEs when it wraps around the torus (it percolates through
   * the periodic medium). @p bridged has one entry per channel.
   */
  PercolationStatistics
  percolation_statistics(const Topology &topology,
                         const std::vector<char> &bridged,
                         unsigned feeding_sides = 0xF);
} // namespace hottear::micro
