// The statistics of a sweep: Student-t confidence intervals, the stress at
// a strain, the onset strain of no feeding.

#include <coupling/rve/sweep_statistics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace hottear::coupling;

TEST(SweepStatistics, StudentQuantiles)
{
  EXPECT_NEAR(student_t_975(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t_975(2), 4.303, 1e-3);
  EXPECT_NEAR(student_t_975(30), 2.042, 1e-3);
  // Beyond the table: t_{0.975, 60} = 2.0003, t_{0.975, 120} = 1.9799.
  EXPECT_NEAR(student_t_975(60), 2.0003, 2e-4);
  EXPECT_NEAR(student_t_975(120), 1.9799, 2e-4);
  EXPECT_TRUE(std::isnan(student_t_975(0)));
}

TEST(SweepStatistics, MeanAndInterval)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 1, 2, 3: mean 2, s = 1, half-width t_{0.975,2} / sqrt(3); the NaN is left out.
  const SampleStatistics s = sample_statistics({ 1, nan, 2, 3 });
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2);
  EXPECT_DOUBLE_EQ(s.standard_deviation, 1);
  EXPECT_NEAR(s.ci95_half_width, 4.303 / std::sqrt(3.), 1e-12);
  // One value: a mean, no interval.
  const SampleStatistics one = sample_statistics({ 5 });
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 5);
  EXPECT_TRUE(std::isnan(one.ci95_half_width));
  EXPECT_TRUE(std::isnan(sample_statistics({}).mean));
}

TEST(SweepStatistics, StressAtStrain)
{
  const StressCurve c{ { 0, 0.01, 0.02 }, { 1, 3, 7 } };
  EXPECT_DOUBLE_EQ(stress_at(c, 0.005), 2);
  EXPECT_DOUBLE_EQ(stress_at(c, 0.015), 5);
  EXPECT_DOUBLE_EQ(stress_at(c, 0.02), 7);
  EXPECT_TRUE(std::isnan(stress_at(c, 0.03))); // not reached
}

TEST(SweepStatistics, DepartureStrain)
{
  // Ideal: 1 everywhere; none: 1.5 at first, then growing.
  const StressCurve ideal{ { 0, 0.01, 0.02, 0.03 }, { 1, 1, 1, 1 } };
  const StressCurve none{ { 0, 0.01, 0.02, 0.03 }, { 1.5, 1.5, 1.8, 2.4 } };
  // Relative difference 0.5 > 0.1 from the start: onset 0.
  EXPECT_DOUBLE_EQ(departure_strain(ideal, none, 0.1), 0);
  // Ratio over its initial 1.5: 1, 1, 1.2, 1.6; 0.1 is crossed halfway to 0.02.
  EXPECT_NEAR(departure_strain(ideal, none, 0.1, DepartureMeasure::initial_ratio), 0.015, 1e-12);
  // Never 100 % beyond the initial ratio.
  EXPECT_TRUE(std::isnan(departure_strain(ideal, none, 1.0, DepartureMeasure::initial_ratio)));
}
