// The dummy RVE against the macro laws it stands for, and the RVE pool's
// bookkeeping: retries, rejected steps, checkpoints, and results that do
// not depend on the thread count or the rank split (a recorded input
// history). Runs on 1 rank (label coupling) and on 2 (label mpi).

#include <gtest/gtest.h>
#include <mpi.h>

#include <macro/feeding/permeability.h>
#include <macro/mechanics/linear_viscous_law.h>

#include <coupling/casting/dummy_rve.h>
#include <coupling/casting/rve_factory.h>
#include <coupling/casting/rve_pool.h>

#include <cmath>
#include <cstring>
#include <sstream>

using namespace hottear;
using namespace hottear::coupling;

namespace
{
  DummyRve::Settings
  settings()
  {
    DummyRve::Settings s;
    s.shear_viscosity = 1e3;
    s.bulk_viscosity  = 2e3;
    s.solid_fraction  = [](const double T) { return std::clamp((918. - T) / 68., 0., 1.); };
    return s;
  }

  micro::MacroInput
  input(const double dxx, const double dyy, const double dxy, const double p, const double T)
  {
    micro::MacroInput in;
    in.strain_rate       = { { dxx, dyy, dxy } };
    in.liquid_pressure   = p;
    in.temperature_start = T + 0.5;
    in.temperature_end   = T;
    return in;
  }

  /** Every number of an output, for bitwise comparisons. */
  std::vector<double>
  numbers(const micro::MacroOutput &o)
  {
    std::vector<double> v = { static_cast<double>(o.status), o.liquid_supply, o.cavitation_margin,
                              o.pore_fraction, o.solid_fraction, o.dissipation,
                              static_cast<double>(o.n_steps) };
    for (unsigned int i = 0; i < 3; ++i)
    {
      v.insert(v.end(), { o.stress[i], o.effective_stress[i], o.permeability[i] });
      v.insert(v.end(), o.tangent[i].begin(), o.tangent[i].end());
    }
    return v;
  }

  bool
  bitwise_equal(const std::vector<double> &a, const std::vector<double> &b)
  {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  }

  /** A recorded input history: point i at step k (smooth, different per point). */
  micro::MacroInput
  recorded(const unsigned int i, const unsigned int k)
  {
    const double s = std::sin(0.3 * k + i), c = std::cos(0.2 * k - 0.5 * i);
    return input(1e-3 * s, -4e-4 * c, 2e-4 * s * c, 0.985e5 - 300. * k * (i % 3), 910. - 0.8 * k - i);
  }
} // namespace

TEST(DummyRve, EffectiveStressAndTangentAreTheMacroLinearViscousLaw)
{
  DummyRve rve(settings(), 1, 0., 900.);
  const double dt = 2.;
  const auto out  = rve.advance(input(3e-3, -1e-3, 5e-4, 1e5, 899.), dt);
  macro::LinearViscousLaw law(1e3, 2e3);
  macro::LawInput li;
  li.time_step              = dt;
  li.strain_increment[0][0] = 3e-3 * dt;
  li.strain_increment[1][1] = -1e-3 * dt;
  li.strain_increment[0][1] = 5e-4 * dt;
  const auto ref = law.update(li, macro::MaterialPointState());
  EXPECT_NEAR(out.effective_stress[0], ref.stress[0][0], 1e-12 * std::abs(ref.stress[0][0]));
  EXPECT_NEAR(out.effective_stress[1], ref.stress[1][1], 1e-12 * std::abs(ref.stress[0][0]));
  EXPECT_NEAR(out.effective_stress[2], ref.stress[0][1], 1e-12 * std::abs(ref.stress[0][0]));
  // Terzaghi: sigma = sigma' - P I.
  EXPECT_EQ(out.stress[0], out.effective_stress[0] - 1e5);
  EXPECT_EQ(out.stress[2], out.effective_stress[2]);
  // The tangent on [D_xx, D_yy, 2 D_xy] is the law's d sigma / d eps times dt.
  const unsigned int ij[3][2] = { { 0, 0 }, { 1, 1 }, { 0, 1 } };
  for (unsigned int r = 0; r < 3; ++r)
    for (unsigned int c = 0; c < 3; ++c)
      EXPECT_NEAR(out.tangent[r][c],
                  ref.tangent[ij[r][0]][ij[r][1]][ij[c][0]][ij[c][1]] * dt * (c == 2 ? 1. : 1.),
                  1e-9)
          << r << ", " << c;
  // Hill-Mandel: the dissipation is sigma' : D.
  EXPECT_NEAR(out.dissipation,
              out.effective_stress[0] * 3e-3 - out.effective_stress[1] * 1e-3 +
                  2. * out.effective_stress[2] * 5e-4,
              1e-12);
  EXPECT_EQ(out.status, micro::MicroStatus::ok);
}

TEST(DummyRve, PermeabilityIsKozenyCarmanBitwise)
{
  DummyRve rve(settings(), 1, 0., 900.);
  const auto out = rve.advance(input(0., 0., 0., 1e5, 880.), 1.);
  const double k = macro::KozenyCarman<2>(50e-6, 180.).scalar((918. - 880.) / 68.);
  EXPECT_EQ(out.permeability[0], k);
  EXPECT_EQ(out.permeability[1], k);
  EXPECT_EQ(out.permeability[2], 0.);
  EXPECT_EQ(out.solid_fraction, (918. - 880.) / 68.);
}

TEST(DummyRve, PoresGrowOnlyWhileCavitatingAndTheRveTears)
{
  auto s               = settings();
  s.tear_pore_fraction = 0.01;
  DummyRve rve(s, 1, 0., 900.);
  // Above the cavitation pressure: no pores, whatever the dilatation.
  auto out = rve.advance(input(1e-3, 1e-3, 0., 0.99e5, 900.), 1.);
  EXPECT_EQ(out.pore_fraction, 0.);
  EXPECT_EQ(out.cavitation_margin, 0.99e5 - 0.98e5);
  // Below: the unfed dilatation tr(D) dt (no g_s change at constant T).
  out = rve.advance(input(1e-3, 1e-3, 0., 0.97e5, 900.), 2.);
  EXPECT_DOUBLE_EQ(out.pore_fraction, 4e-3);
  EXPECT_EQ(out.status, micro::MicroStatus::ok);
  out = rve.advance(input(2e-3, 2e-3, 0., 0.97e5, 900.), 2.);
  EXPECT_DOUBLE_EQ(out.pore_fraction, 12e-3);
  EXPECT_EQ(out.status, micro::MicroStatus::torn);
  // Torn stays torn.
  out = rve.advance(input(0., 0., 0., 1e5, 900.), 1.);
  EXPECT_EQ(out.status, micro::MicroStatus::torn);
}

TEST(DummyRve, SaveLoadContinuesBitwiseAndRestoreUndoesOneAdvance)
{
  DummyRve a(settings(), 7, 0., 905.);
  for (unsigned int k = 0; k < 5; ++k)
    a.advance(recorded(1, k), 1.5);
  std::stringstream state;
  a.save(state);
  DummyRve b(settings(), 7, 3., 850.);
  b.load(state);
  for (unsigned int k = 5; k < 12; ++k)
    EXPECT_TRUE(bitwise_equal(numbers(a.advance(recorded(1, k), 1.5)),
                              numbers(b.advance(recorded(1, k), 1.5))));
  const auto first = numbers(a.advance(recorded(1, 12), 1.5));
  a.restore();
  EXPECT_TRUE(bitwise_equal(first, numbers(a.advance(recorded(1, 12), 1.5))));
  std::stringstream garbage("not a state");
  EXPECT_THROW(b.load(garbage), std::runtime_error);
}

TEST(DummyRve, InjectedFailuresCountTheAdvancesCoveringTheirTime)
{
  CouplingParameters p;
  p.dummy.failures = { { 0, 10., "retry" }, { 1, 10., "cut" }, { 2, 10., "persistent" } };
  for (unsigned int point = 0; point < 3; ++point)
  {
    auto rve = make_rve(p, settings(), point, 0., 900.);
    EXPECT_EQ(rve->advance(recorded(0, 0), 5.).status, micro::MicroStatus::ok);
    // The step covering t = 10 s fails ...
    const auto out = rve->advance(recorded(0, 1), 5.);
    EXPECT_EQ(out.status, micro::MicroStatus::failed);
    EXPECT_NE(out.reason.find("injected failure (Coupling/Dummy/Failure)"), std::string::npos);
    rve->restore();
    // ... then a sub-step covering it: passes for retry only.
    EXPECT_EQ(rve->advance(recorded(0, 1), 1.).status, micro::MicroStatus::ok);
    const auto sub = rve->advance(recorded(0, 1), 4.);
    EXPECT_EQ(sub.status, point == 0 ? micro::MicroStatus::ok : micro::MicroStatus::failed);
    if (point == 0)
      continue;
    rve->restore();
    // The cut step covering it: passes for cut, not for persistent.
    EXPECT_EQ(rve->advance(recorded(0, 1), 4.).status,
              point == 1 ? micro::MicroStatus::ok : micro::MicroStatus::failed);
  }
}

namespace
{
  /** Runs the recorded history through a pool; every accepted output of every point. */
  std::vector<std::vector<double>>
  run_pool(const unsigned int threads, const MPI_Comm comm, const double reuse = 0.)
  {
    CouplingParameters p;
    p.threads          = threads;
    p.reuse_threshold  = reuse;
    p.retry_substeps   = 3;
    p.dummy.failures   = { { 2, 12., "retry" }, { 5, 20., "cut" } };
    RvePool pool(p, settings(), comm);
    for (unsigned int i = 0; i < 10; ++i)
      pool.add_point({ { 0.01 * i, 0.005, 0. } }, 0., 910. - i);
    pool.accept_points();
    std::vector<std::vector<double>> history;
    for (unsigned int k = 0; k < 30; ++k)
    {
      std::vector<micro::MacroInput> inputs;
      for (unsigned int i = 0; i < 10; ++i)
        inputs.push_back(recorded(i, k));
      auto failed = pool.advance(inputs, 2.);
      if (!failed.empty())
      {
        // As the coupling does: reject, then the step in two halves.
        pool.reject_step();
        for (unsigned int half = 0; half < 2; ++half)
        {
          failed = pool.advance(inputs, 1.);
          EXPECT_TRUE(failed.empty()) << "step " << k;
          pool.accept_step();
        }
      }
      else
        pool.accept_step();
      for (const auto &point : pool.points())
      {
        history.push_back(numbers(point.output));
        history.back().push_back(static_cast<double>(point.n_rve_steps));
      }
    }
    return history;
  }
} // namespace

TEST(RvePool, ResultsAreBitwiseTheSameWhateverTheThreadsAndRanks)
{
  const auto reference = run_pool(1, MPI_COMM_SELF);
  const auto threads   = run_pool(3, MPI_COMM_SELF);
  const auto ranks     = run_pool(2, MPI_COMM_WORLD);
  ASSERT_EQ(reference.size(), threads.size());
  ASSERT_EQ(reference.size(), ranks.size());
  for (std::size_t k = 0; k < reference.size(); ++k)
  {
    EXPECT_TRUE(bitwise_equal(reference[k], threads[k])) << "record " << k;
    EXPECT_TRUE(bitwise_equal(reference[k], ranks[k])) << "record " << k;
  }
  // The failures were met and recovered: the retried point took sub-steps.
  EXPECT_GT(reference.back().back(), 30.);
}

TEST(RvePool, RejectedStepsAndCheckpointsRepeatBitwise)
{
  CouplingParameters p;
  RvePool pool(p, settings(), MPI_COMM_WORLD);
  for (unsigned int i = 0; i < 4; ++i)
    pool.add_point({ { 0.01 * i, 0.005, 0. } }, 0., 905.);
  pool.accept_points();
  std::vector<micro::MacroInput> inputs;
  for (unsigned int step = 0; step < 6; ++step)
  {
    inputs.clear();
    for (unsigned int i = 0; i < 4; ++i)
      inputs.push_back(recorded(i, step));
    pool.advance(inputs, 1.);
    pool.accept_step();
  }
  std::stringstream checkpoint;
  pool.save(checkpoint);
  inputs.clear();
  for (unsigned int i = 0; i < 4; ++i)
    inputs.push_back(recorded(i, 6));
  pool.advance(inputs, 1.);
  std::vector<std::vector<double>> first;
  for (unsigned int i = 0; i < 4; ++i)
    first.push_back(numbers(pool.trial_output(i)));
  pool.reject_step();
  pool.advance(inputs, 1.);
  for (unsigned int i = 0; i < 4; ++i)
    EXPECT_TRUE(bitwise_equal(first[i], numbers(pool.trial_output(i))));
  RvePool resumed(p, settings(), MPI_COMM_WORLD);
  resumed.load(checkpoint);
  resumed.advance(inputs, 1.);
  for (unsigned int i = 0; i < 4; ++i)
    EXPECT_TRUE(bitwise_equal(first[i], numbers(resumed.trial_output(i))));
}

TEST(RvePool, ReuseSharesSolvesOfSimilarPointsOnly)
{
  CouplingParameters p;
  p.reuse_threshold = 0.05;
  RvePool pool(p, settings(), MPI_COMM_SELF);
  for (unsigned int i = 0; i < 3; ++i)
    pool.add_point({ { 0.01 * i, 0.005, 0. } }, 0., 905.);
  pool.accept_points();
  // Points 0 and 1 within 1 % of each other, point 2 far.
  std::vector<micro::MacroInput> inputs = { input(1e-3, -1e-3, 0., 1e5, 900.),
                                            input(1.01e-3, -1e-3, 0., 1e5, 900.),
                                            input(5e-3, 1e-3, 0., 1e5, 880.) };
  pool.advance(inputs, 1.);
  ASSERT_EQ(pool.reused().size(), 1u);
  EXPECT_EQ(pool.reused()[0].first, 1u);
  EXPECT_EQ(pool.reused()[0].second, 0u);
  // The leader's output, without an RVE step of the follower's own.
  auto shared    = pool.trial_output(1);
  EXPECT_EQ(shared.n_steps, 0u);
  shared.n_steps = pool.trial_output(0).n_steps;
  EXPECT_TRUE(bitwise_equal(numbers(pool.trial_output(0)), numbers(shared)));
  // The error of the shared solve is within the threshold (a linear response).
  DummyRve own(settings(), 2, 0., 905.);
  const auto exact = own.advance(inputs[1], 1.);
  EXPECT_LE(std::abs(pool.trial_output(1).effective_stress[0] - exact.effective_stress[0]),
            0.05 * std::abs(exact.effective_stress[0]));
  pool.accept_step();
  EXPECT_EQ(pool.points()[1].status, "reused");
}

TEST(RvePool, ReuseNeedsAlikeHistories)
{
  CouplingParameters p;
  p.reuse_threshold = 0.05;
  RvePool pool(p, settings(), MPI_COMM_SELF);
  for (unsigned int i = 0; i < 2; ++i)
    pool.add_point({ { 0.01 * i, 0.005, 0. } }, 0., 905.);
  pool.accept_points();
  // Point 1 pulled apart under a low liquid pressure: it forms pores, point 0 does not.
  pool.advance({ input(1e-3, -1e-3, 0., 1e5, 900.), input(5e-2, 5e-2, 0., 0.5e5, 900.) }, 1.);
  pool.accept_step();
  ASSERT_EQ(pool.points()[0].output.pore_fraction, 0.);
  ASSERT_GT(pool.points()[1].output.pore_fraction, 0.05 * settings().tear_pore_fraction);
  const double pores = pool.points()[1].output.pore_fraction;
  // The same inputs now, but unlike histories: each keeps its own solve and pores.
  const auto same = input(1e-3, -1e-3, 0., 1e5, 899.);
  pool.advance({ same, same }, 1.);
  EXPECT_TRUE(pool.reused().empty());
  pool.accept_step();
  EXPECT_GE(pool.points()[1].output.pore_fraction, pores);
  EXPECT_EQ(pool.points()[0].output.pore_fraction, 0.);
}

int
main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0)
  {
    // One report: rank 0's.
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
