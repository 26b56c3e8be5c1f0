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
   * Per channel, whether its faces no longer overlap in @p state (L_c = 0:
   * the tangential displacement reached the faces' own lengths; bridges
   * and faces that solidified away excluded). Such a channel's element
   * takes the L_c -> 0 rule with its lever lengths clamped to the faces:
   * the trigger of a neighbour revision.
   */
  std::vector<char>
  faces_slid_past(const Topology &topology,
                  const SolidState &solid,
                  const SolidFaces &faces,
                  const NetworkState &state);

  /**
   * Empty while every slip stays within max(face length, @p mean_grain_diameter / 4);
   * otherwise the message naming the first pair beyond: new neighbours
   * would meet without a channel between them, and the run must stop
   * (until the channel list is revised).
   */
  std::string
  slid_too_far(const Topology &topology,
               const SolidState &solid,
               const SolidFaces &faces,
               const NetworkState &state,
               double mean_grain_diameter);
} // namespace hottear::micro
