// The tension test's measures (issue 12, item j): stresses per the RVE's
// size, so that a mirrored RVE reports the same stresses.

#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace hottear::micro;

// The RVE mirrored in x (x -> W - x) and pulled on its right side is the
// original pulled on its left: by the frame invariance of the solve and the
// balance of the external forces, the same stresses. Per the side's own
// length l the mirror gave +0.18 % at strain 0 (l_right != l_left); per the
// box's size it is exact to round-off (1e-12 relative; with P_0 the
// round-off of P_0 l), with and without feeding.
TEST(TensionMeasures, MirroredRveHasTheSameStresses)
{
  RandomNucleiParameters p;
  p.n_grains          = 200;
  p.seed              = 1;
  const Nuclei nuclei = generate_random_nuclei(p);
  Nuclei mirrored     = nuclei;
  for (Point &x : mirrored.positions)
    x.x() = nuclei.box.width - x.x();
  const Topology original = tessellate(nuclei, BoundaryKind::box);
  const Topology mirror   = tessellate(mirrored, BoundaryKind::box);
  ASSERT_EQ(original.n_channels(), mirror.n_channels());
  for (const bool feeding : { true, false })
    for (const double P_0 : { 0., -20e3 })
    {
      SCOPED_TRACE(std::string(feeding ? "fed" : "unfed") + ", P_0 " + std::to_string(P_0));
      TensionParameters t;
      t.ideal_feeding       = feeding;
      t.pressure            = P_0;
      t.final_strain        = 0.005;
      const TensionResult a = run_tension_test(original,
                                               uniform_solid_state(original, 0.92),
                                               MechanicsParameters(),
                                               t,
                                               StepParameters(),
                                               reference_state(original));
      const TensionResult b = run_tension_test(mirror,
                                               uniform_solid_state(mirror, 0.92),
                                               MechanicsParameters(),
                                               t,
                                               StepParameters(),
                                               reference_state(mirror));
      ASSERT_FALSE(a.ended_early || b.ended_early);
      const TensionRecord &a0 = a.history.front(), &b0 = b.history.front();
      // With P_0 the side force carries -P_0 l (25 N/m against 4e-5 N/m of
      // viscous force): its round-off, 1e-15 |P_0|, adds to the tolerance.
      const double tol = 1e-12 * std::abs(a0.effective_stress_xx) + 1e-15 * std::abs(P_0);
      EXPECT_NEAR(b0.effective_stress_xx, a0.effective_stress_xx, tol);
      EXPECT_NEAR(b0.effective_stress_yy, a0.effective_stress_yy, tol);
      EXPECT_NEAR(b0.stress_xx, a0.stress_xx, tol);
      // The old measure (force per the pulled side's own length l) differs
      // by the ratio of the two sides' lengths.
      const double l_ratio = b0.right_length / a0.right_length - 1;
      std::cout << "l_right mirrored / original - 1 = " << l_ratio << "\n";
      EXPECT_GT(std::abs(l_ratio), 1e-6);
      // Along the run the two integrate the same motion in frames that
      // differ by the pull: the same steps, stresses to 1e-9.
      ASSERT_EQ(a.history.size(), b.history.size());
      const TensionRecord &a1 = a.history.back(), &b1 = b.history.back();
      EXPECT_NEAR(
          b1.effective_stress_xx, a1.effective_stress_xx, 1e-9 * std::abs(a1.effective_stress_xx));
    }
}
