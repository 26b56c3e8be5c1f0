#pragma once

#include <micro/coalescence/coalescence.h>
#include <micro/mechanics/network_system.h>

#include <string>
#include <vector>

namespace hottear::micro
{
  /**
   * Pieces of the tension test's stepping loop (run_tension_test) that do
   * not depend on its load: the coalescence rule under load, the half-widths
   * a trial step gives, the balance check, the sliding limit and the
   * tearing test. Rules and their measured consequences: docs/theory.md
   * section 7.
   */

  /**
   * Per channel, the undercooling Delta T_b its film needs at h = d/2
   * before it bridges (spec section 2; 0 for attractive boundaries), K,
   * from the misorientation of its two grains.
   */
  std::vector<double>
  bridging_undercoolings(const Topology &topology, const CoalescenceParameters &parameters);

  /** Half-width of every channel in @p state (bridges included), m. */
  std::vector<double>
  half_widths(const Topology &topology,
              const SolidState &solid,
              const SolidFaces &faces,
              const NetworkState &state);

  /**
   * Per channel, its mechanical opening (Delta . n)/2 in @p state: the
   * half-width is H(1 - sqrt g) plus this, m. What RveSolidification needs
   * to apply the coalescence rule to the film as deformed.
   */
  std::vector<double>
  mechanical_openings(const Topology &topology, const NetworkState &state);

  /**
   * Empty when the mass and force balances of @p solution hold to
   * @p tolerance (relative, row by row); otherwise why not, naming the
   * worst balances and the refinement done.
   */
  std::string
  balance_failure(const NetworkSolution &solution, double tolerance);

  /**
   * Empty while every liquid channel's faces still overlap; otherwise the
   * neighbour-change message naming the first channel whose faces slid
   * past each other (overlap L_c = 0: the tangential displacement reached
   * the faces' own lengths, where the centred lever lengths would turn
   * negative).
   */
  std::string
  slid_past(const Topology &topology,
            const SolidState &solid,
            const SolidFaces &faces,
            const NetworkState &state);
} // namespace hottear::micro
