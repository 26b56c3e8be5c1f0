// Coalescence rule (attractive / repulsive boundaries) and percolation of
// the solid (clusters) and of the liquid (isolated channels).

#include <micro/base/exceptions.h>
#include <micro/coalescence/coalescence.h>
#include <micro/tessellation/tessellation.h>

#include <gtest/gtest.h>

#include "lattices.h"

#include <cmath>

using namespace hottear::micro;
using hottear::micro::testing::message_of;
using hottear::micro::testing::square_lattice;

TEST(Coalescence, MisorientationHasTheSixFoldSymmetry)
{
  EXPECT_NEAR(misorientation(0.1, 0.1 + M_PI / 3), 0, 1e-15);
  EXPECT_NEAR(misorientation(0, M_PI / 6), M_PI / 6, 1e-15);
  EXPECT_NEAR(misorientation(0.05, M_PI / 3 - 0.05), 0.1, 1e-15);
  EXPECT_NEAR(misorientation(0.3, 0.2), misorientation(0.2, 0.3), 0);
}

TEST(Coalescence, ReadShockleyUpToTheCutOff)
{
  const CoalescenceParameters p;
  EXPECT_EQ(grain_boundary_energy(0, p), 0);
  EXPECT_NEAR(grain_boundary_energy(p.cutoff_angle * (1 - 1e-9), p), p.high_angle_energy, 1e-9);
  EXPECT_EQ(grain_boundary_energy(M_PI / 6, p), p.high_angle_energy);
  double previous = 0;
  for (int k = 1; k <= 100; ++k)
  {
    const double g = grain_boundary_energy(p.cutoff_angle * k / 100, p);
    EXPECT_GT(g, previous) << "increasing up to the cut-off";
    previous = g;
  }
  // t (1 - ln t) at t = 1/2.
  EXPECT_NEAR(grain_boundary_energy(p.cutoff_angle / 2, p), p.high_angle_energy * 0.5 * (1 + std::log(2.)), 1e-15);
}

TEST(Coalescence, LowAnglesAttractHighAnglesRepel)
{
  const CoalescenceParameters p;
  // gamma_gb = 2 gamma_sl = 0.32 J/m^2 where t (1 - ln t) = 0.32 / 0.324; solve by bisection.
  double lo = 0, hi = p.cutoff_angle;
  for (int k = 0; k < 200; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (grain_boundary_energy(mid, p) < 0.32 ? lo : hi) = mid;
  }
  EXPECT_TRUE(is_attractive(lo * (1 - 1e-6), p));
  EXPECT_FALSE(is_attractive(hi * (1 + 1e-6), p));
  EXPECT_EQ(bridging_undercooling(0.01, p), 0);
  EXPECT_NEAR(bridging_undercooling(M_PI / 6, p), (0.324 - 0.32) / (1.1e6 * 5e-9), 1e-12);
  EXPECT_EQ(message_of<InputError>([] {
              CoalescenceParameters q;
              q.cutoff_angle = 1;
              check_coalescence(q);
            }),
            "Solidification/Cut-off angle = 1: it must lie in (0, pi/6] radians (the largest 2-D misorientation "
            "is 30 degrees).");
}

TEST(Percolation, ClustersMergeThroughChains)
{
  const Topology t = tessellate(square_lattice(4, 100e-6, false), BoundaryKind::box);
  std::vector<char> bridged(t.n_channels(), 0);
  PercolationStatistics s = percolation_statistics(t, bridged);
  EXPECT_EQ(s.n_clusters, 16u);
  EXPECT_EQ(s.n_isolated_channels, 0u);
  EXPECT_EQ(s.n_liquid_channels, t.n_channels());
  // Bridge a chain along the bottom row: grains 0-1-2-3 (in whatever order the channels come).
  unsigned chained = 0;
  for (unsigned c = 0; c < t.n_channels(); ++c)
  {
    const Point a = t.grains[t.channels[c].grains[0]].nucleus, b = t.grains[t.channels[c].grains[1]].nucleus;
    if (a.y() < 100e-6 && b.y() < 100e-6)
    {
      bridged[c] = 1;
      ++chained;
    }
  }
  ASSERT_EQ(chained, 3u);
  s = percolation_statistics(t, bridged);
  EXPECT_EQ(s.n_clusters, 13u);
  EXPECT_DOUBLE_EQ(s.largest_cluster_fraction, 4. / 16);
}

TEST(Percolation, LiquidCutOffFromTheFeedingSidesIsIsolated)
{
  const Topology t = tessellate(square_lattice(4, 100e-6, false), BoundaryKind::box);
  // Keep liquid only the channels touching the centre vertex (2a, 2a): a
  // liquid cross whose ends are interior vertices, surrounded by bridges.
  std::vector<char> bridged(t.n_channels(), 1);
  unsigned kept = 0;
  for (unsigned c = 0; c < t.n_channels(); ++c)
    for (const unsigned v : t.channels[c].vertices)
      if ((t.vertices[v].position - Point(200e-6, 200e-6)).norm() < 1e-9)
      {
        bridged[c] = 0;
        ++kept;
      }
  ASSERT_EQ(kept, 4u);
  PercolationStatistics s = percolation_statistics(t, bridged);
  EXPECT_EQ(s.n_liquid_channels, 4u);
  EXPECT_EQ(s.n_isolated_channels, 4u);
  EXPECT_EQ(s.isolated_channel_fraction, 1.0);
  EXPECT_EQ(s.n_clusters, 1u);
  // Open one channel from the cross's end to the left side: fed again.
  for (unsigned c = 0; c < t.n_channels(); ++c)
  {
    const Point p0 = t.vertices[t.channels[c].vertices[0]].position, p1 = t.vertices[t.channels[c].vertices[1]].position;
    if (std::abs(p0.y() - 200e-6) < 1e-9 && std::abs(p1.y() - 200e-6) < 1e-9 && std::min(p0.x(), p1.x()) < 1e-9)
      bridged[c] = 0;
  }
  s = percolation_statistics(t, bridged);
  EXPECT_EQ(s.n_isolated_channels, 0u) << "the horizontal line from the left side reaches the cross";
  // Fed only from the top: the same network is isolated.
  s = percolation_statistics(t, bridged, side_bit(Side::top));
  EXPECT_EQ(s.n_isolated_channels, s.n_liquid_channels);
}

TEST(Percolation, PeriodicLiquidIsFedWhenItWraps)
{
  const Topology t = tessellate(square_lattice(4, 100e-6, false), BoundaryKind::periodic);
  std::vector<char> bridged(t.n_channels(), 0);
  EXPECT_EQ(percolation_statistics(t, bridged).n_isolated_channels, 0u);
  // One liquid channel alone: a pocket.
  std::fill(bridged.begin(), bridged.end(), 1);
  bridged[0] = 0;
  const PercolationStatistics s = percolation_statistics(t, bridged);
  EXPECT_EQ(s.n_liquid_channels, 1u);
  EXPECT_EQ(s.n_isolated_channels, 1u);
  // A full row of channels with normal x (a vertical liquid line) wraps around.
  std::fill(bridged.begin(), bridged.end(), 1);
  for (unsigned c = 0; c < t.n_channels(); ++c)
    if (std::abs(std::abs(t.channels[c].normal.x()) - 1) < 1e-12 &&
        std::abs(t.vertices[t.channels[c].vertices[0]].position.x() - 100e-6) < 1e-9)
      bridged[c] = 0;
  const PercolationStatistics line = percolation_statistics(t, bridged);
  EXPECT_EQ(line.n_liquid_channels, 4u);
  EXPECT_EQ(line.n_isolated_channels, 0u);
}
