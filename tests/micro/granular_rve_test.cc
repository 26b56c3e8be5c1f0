// The granular RVE as a component (micro::MicroModel): advance, restore,
// save/load bitwise, bad state files, statuses.

#include <micro/base/binary_io.h>
#include <micro/base/exceptions.h>
#include <micro/mechanics/step_record.h>
#include <micro/rve/granular_rve.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

using namespace hottear::micro;

namespace
{
  GranularRveParameters
  small_rve(const bool solidify = false)
  {
    GranularRveParameters p;
    p.nuclei.n_grains = 80;
    p.nuclei.seed     = 1;
    p.solid_fraction  = 0.9;
    if (solidify)
    {
      p.solidify             = true;
      p.initial_temperature  = 911; // gs ~ 0.9 (Scheil: c_l = c_0 (1 - g)^(k - 1))
      p.solidify_during_load = true;
    }
    return p;
  }

  MacroInput
  load(const double T0 = 929.5, const double T1 = 929.4)
  {
    MacroInput in;
    in.strain_rate       = { { 4e-3, -1e-3, 1e-3 } };
    in.liquid_pressure   = -1e4;
    in.temperature_start = T0;
    in.temperature_end   = T1;
    return in;
  }

  /** Bitwise equality of two outputs (every number, the status and the reason). */
  void
  expect_identical(const MacroOutput &a, const MacroOutput &b)
  {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(0, std::memcmp(a.stress.data(), b.stress.data(), sizeof(a.stress)));
    EXPECT_EQ(0, std::memcmp(a.effective_stress.data(), b.effective_stress.data(), sizeof(a.stress)));
    EXPECT_EQ(0, std::memcmp(&a.tangent, &b.tangent, sizeof(a.tangent)));
    EXPECT_EQ(0, std::memcmp(a.permeability.data(), b.permeability.data(), sizeof(a.permeability)));
    EXPECT_EQ(0, std::memcmp(&a.liquid_supply, &b.liquid_supply, sizeof(double)));
    EXPECT_EQ(0, std::memcmp(&a.cavitation_margin, &b.cavitation_margin, sizeof(double)));
    EXPECT_EQ(0, std::memcmp(&a.dissipation, &b.dissipation, sizeof(double)));
    EXPECT_EQ(0, std::memcmp(&a.solid_fraction, &b.solid_fraction, sizeof(double)));
    EXPECT_EQ(a.n_steps, b.n_steps);
  }

  void
  expect_identical(const NetworkState &a, const NetworkState &b)
  {
    ASSERT_EQ(a.displacement.size(), b.displacement.size());
    EXPECT_EQ(0, std::memcmp(a.displacement.data(), b.displacement.data(), a.displacement.size() * sizeof(Point)));
    EXPECT_EQ(0, std::memcmp(a.displacement_gradient.data(), b.displacement_gradient.data(), 4 * sizeof(double)));
    EXPECT_EQ(a.bridged, b.bridged);
  }

  std::string
  error_of(GranularRve &rve, const std::string &bytes)
  {
    std::istringstream in(bytes);
    try
    {
      rve.load(in, "state.bin");
    }
    catch (const BinaryFormatError &e)
    {
      return e.what();
    }
    return "";
  }
} // namespace

TEST(GranularRve, AdvanceReportsTheMacroscopicResponse)
{
  GranularRve rve(small_rve());
  const MacroOutput out = rve.advance(load(), 0.25);
  ASSERT_EQ(out.status, MicroStatus::ok) << out.reason;
  EXPECT_GT(out.n_steps, 1u);
  const double area = deformed_area(rve.topology().box, rve.state().displacement_gradient);
  EXPECT_NEAR(out.liquid_supply, 3e-3 * area, 1e-12 * 3e-3 * area) << "tr(D) A";
  // sigma' = T [D_xx, D_yy, 2 D_xy] at the end geometry; sigma = sigma' - P I.
  const double D[3] = { 4e-3, -1e-3, 2e-3 };
  for (unsigned r = 0; r < 3; ++r)
  {
    double s = 0;
    for (unsigned c = 0; c < 3; ++c)
      s += out.tangent[r][c] * D[c];
    EXPECT_NEAR(out.effective_stress[r], s, 1e-9 * std::abs(out.effective_stress[0]));
  }
  EXPECT_DOUBLE_EQ(out.stress[0], out.effective_stress[0] + 1e4);
  EXPECT_DOUBLE_EQ(out.stress[2], out.effective_stress[2]);
  EXPECT_GT(out.permeability[0], 0);
  EXPECT_GT(out.permeability[1], 0);
  EXPECT_GT(out.cavitation_margin, 0);
  EXPECT_NEAR(out.solid_fraction, 0.9, 1e-12);
  // F = I + G follows dF/dt = D F (forward Euler: first order in |D| dt).
  EXPECT_NEAR(rve.state().displacement_gradient(0, 0), std::expm1(4e-3 * 0.25), 1e-3 * 1e-3);
}

TEST(GranularRve, RestoreThenAdvanceEqualsOneAdvanceBitwise)
{
  // Also for an RVE that solidifies during the load: the rejected step's
  // solid state must not leak into the redo (it did: 2.2e-6 relative in
  // sigma'_xx).
  for (const bool solidify : { false, true })
  {
    SCOPED_TRACE(solidify ? "solidifying" : "frozen");
    GranularRve a(small_rve(solidify)), b(small_rve(solidify));
    a.advance(load(), 0.1);
    b.advance(load(), 0.1);
    const MacroOutput one = a.advance(load(929.4, 929.2), 0.2);
    ASSERT_EQ(one.status, MicroStatus::ok) << one.reason;
    MacroInput other      = load(929.4, 928.9);
    other.strain_rate     = { { -2e-3, 5e-3, 0 } };
    b.advance(other, 0.2); // a rejected macro step
    b.restore();
    const MacroOutput again = b.advance(load(929.4, 929.2), 0.2);
    expect_identical(one, again);
    expect_identical(a.state(), b.state());
  }
}

TEST(GranularRve, SaveLoadContinuesBitwise)
{
  for (const bool solidify : { false, true })
  {
    GranularRve straight(small_rve(solidify)), first(small_rve(solidify)), second(small_rve(solidify));
    MacroOutput expected, got;
    for (unsigned k = 0; k < 4; ++k)
      expected = straight.advance(load(929.5 - 0.1 * k, 929.4 - 0.1 * k), 0.1);
    for (unsigned k = 0; k < 2; ++k)
      first.advance(load(929.5 - 0.1 * k, 929.4 - 0.1 * k), 0.1);
    std::stringstream file;
    first.save(file);
    second.load(file, "state.bin");
    for (unsigned k = 2; k < 4; ++k)
      got = second.advance(load(929.5 - 0.1 * k, 929.4 - 0.1 * k), 0.1);
    ASSERT_EQ(expected.status, MicroStatus::ok) << expected.reason;
    expect_identical(expected, got);
    expect_identical(straight.state(), second.state());
    EXPECT_EQ(straight.n_steps(), second.n_steps());
    EXPECT_EQ(straight.time(), second.time());
  }
}

TEST(GranularRve, BadStateFilesGiveClearErrors)
{
  GranularRve rve(small_rve());
  rve.advance(load(), 0.05);
  std::stringstream file;
  rve.save(file);
  const std::string good = file.str();
  GranularRve target(small_rve());
  EXPECT_EQ(error_of(target, good), "");

  std::string corrupt = good;
  corrupt[corrupt.size() - 100] ^= 0x10;
  EXPECT_EQ(error_of(target, corrupt),
            "state.bin: corrupt: the checksum of the state does not match its header (written by "
            "hottear 0.1.0)");

  const std::string truncated = good.substr(0, good.size() - 10);
  EXPECT_EQ(error_of(target, truncated),
            "state.bin: truncated: the header announces " +
                std::to_string(good.size() - 42) + " bytes of state, the file holds " +
                std::to_string(good.size() - 52) + " (written by hottear 0.1.0)");

  EXPECT_EQ(error_of(target, "# a text file\n"), "state.bin: not a HTRVEST1 file (wrong magic bytes)");
  EXPECT_EQ(error_of(target, good.substr(0, 10)), "state.bin: truncated reading the format version at byte 8");

  std::string version = good;
  version[8]          = 7;
  EXPECT_EQ(error_of(target, version), "state.bin: format version 7, this hottear reads version 1 only");

  GranularRveParameters other = small_rve();
  other.nuclei.seed           = 2;
  GranularRve different(other);
  EXPECT_EQ(error_of(different, good), "state.bin: incompatible: written for seed = 1, this RVE has 2");

  // Parameters the fingerprint missed (only viscosity of the mechanics).
  GranularRveParameters tolerance = small_rve();
  tolerance.steps.balance_tolerance = 1e-9;
  GranularRve looser(tolerance);
  EXPECT_EQ(error_of(looser, good),
            "state.bin: incompatible: written for balance tolerance = 1e-10, this RVE has 1e-09");
  GranularRveParameters tear = small_rve();
  tear.steps.tear_velocity_ratio = 50;
  GranularRve slower(tear);
  EXPECT_EQ(error_of(slower, good),
            "state.bin: incompatible: written for tear velocity ratio = 100, this RVE has 50");
}

TEST(GranularRve, CavitationTearsAndFailuresAreStatusesNotExceptions)
{
  GranularRve rve(small_rve());
  MacroInput in      = load();
  in.liquid_pressure = -2e6; // below -I/h of the widest films
  const MacroOutput out = rve.advance(in, 0.01);
  EXPECT_EQ(out.status, MicroStatus::torn);
  EXPECT_LT(out.cavitation_margin, 0);
  EXPECT_NE(out.reason.find("below its cavitation pressure"), std::string::npos) << out.reason;
  EXPECT_THROW(rve.advance(in, 0), std::invalid_argument);
}

TEST(GranularRve, DenseRveAdvancesWhereThePressureDatumLookedUnbalanced)
{
  // The datum's balance is the sum of its network's balances: measured
  // against its own row's magnitude, round-off looked like 2.5e-8 imbalance
  // and this RVE failed at step 0.
  GranularRveParameters p;
  p.nuclei.n_grains = 120;
  p.nuclei.seed     = 5;
  p.solid_fraction  = 0.9;
  GranularRve rve(p);
  const MacroOutput out = rve.advance(load(), 0.25);
  EXPECT_EQ(out.status, MicroStatus::ok) << out.reason;
  EXPECT_GT(out.n_steps, 1u);
}

TEST(GranularRve, DenseUndrainedRveLocks)
{
  // An undrained dense cell cannot follow a dilating D: it jams (it used to
  // end "unbalanced" at vertex 0, the datum, with mass imbalance 1.4e-10).
  GranularRveParameters p;
  p.nuclei.n_grains = 60;
  p.solid_fraction  = 0.98;
  p.feeding         = MacroFeeding::undrained;
  GranularRve rve(p);
  MacroInput in;
  in.strain_rate = { { 4e-3, -1e-3, 1e-3 } };
  MacroOutput out;
  for (unsigned k = 0; k < 40 && out.status == MicroStatus::ok; ++k)
    out = rve.advance(in, 0.5);
  ASSERT_EQ(out.status, MicroStatus::locked) << out.reason;
  EXPECT_NE(out.reason.find("the RVE has jammed"), std::string::npos) << out.reason;
}

TEST(GranularRve, RefusesPoreNucleation)
{
  // Nucleation under the macro load failed at step 1 (force imbalance
  // 3e-9..2e-8): refused with a message instead.
  GranularRveParameters p = small_rve();
  p.nucleate_pores        = true;
  try
  {
    GranularRve rve(p);
    FAIL() << "nucleate_pores = true was accepted";
  }
  catch (const InputError &e)
  {
    EXPECT_STREQ(e.what(),
                 "pore nucleation under a macroscopic load is not implemented (the pores' gauge "
                 "shift balances only the liquid vertices, and the first step after a nucleation "
                 "cannot be balanced): nucleate pores must be false");
  }
}

TEST(GranularRve, StressIsTangentTimesStrainRatePlusTheShrinkageStress)
{
  // Solidifying during the load, the shrinkage flow adds an affine part:
  // sigma' = T e + sigma'_0 (sigma' - T e was 1.15 of sigma'), and the
  // dissipation beyond sigma' : D is the shrinkage power. Frozen: sigma'_0 = 0
  // and Hill-Mandel holds exactly.
  const double e[3] = { 4e-3, -1e-3, 2e-3 }; // [D_xx, D_yy, 2 D_xy] of load()
  for (const bool solidify : { false, true })
  {
    SCOPED_TRACE(solidify ? "solidifying" : "frozen");
    GranularRve rve(small_rve(solidify));
    MacroOutput out;
    for (unsigned k = 0; k < 3; ++k)
    {
      out = rve.advance(load(929.5 - 0.1 * k, 929.4 - 0.1 * k), 0.1);
      ASSERT_EQ(out.status, MicroStatus::ok) << out.reason;
    }
    const double scale = std::abs(out.effective_stress[0]) + std::abs(out.effective_stress[1]);
    double affine      = 0; // |sigma' - T e| / |sigma'|
    for (unsigned r = 0; r < 3; ++r)
    {
      double s = out.shrinkage_stress[r];
      for (unsigned c = 0; c < 3; ++c)
        s += out.tangent[r][c] * e[c];
      EXPECT_NEAR(out.effective_stress[r], s, 1e-10 * scale) << "component " << r;
      affine = std::max(affine, std::abs(out.shrinkage_stress[r]) / scale);
    }
    const double work = out.effective_stress[0] * e[0] + out.effective_stress[1] * e[1] +
                        out.effective_stress[2] * e[2];
    EXPECT_DOUBLE_EQ(out.dissipation, work + out.shrinkage_power);
    std::cout << "[ measured ] " << (solidify ? "solidifying" : "frozen")
              << ": |sigma'_0| / |sigma'| = " << affine << ", shrinkage power "
              << out.shrinkage_power << " of dissipation " << out.dissipation << " W/m^2\n";
    if (solidify)
    {
      EXPECT_GT(affine, 1e-2) << "the shrinkage stress is not negligible here";
      EXPECT_GT(std::abs(out.shrinkage_power), 1e-3 * out.dissipation);
    }
    else
    {
      EXPECT_EQ(affine, 0);
      EXPECT_NEAR(out.shrinkage_power, 0, 1e-10 * out.dissipation) << "Hill-Mandel";
    }
  }
}

TEST(GranularRve, StateFileDoesNotGrowWithTheNumberOfAdvances)
{
  // The engine kept every micro step's record (in memory and in the state
  // file): a coupled casting advances an RVE thousands of steps.
  GranularRve rve(small_rve());
  std::size_t size_after[2] = { 0, 0 };
  unsigned steps_after[2]   = { 0, 0 };
  for (unsigned k = 0, n = 0; k < 2; ++k)
  {
    for (; n < 2 + 6 * k; ++n)
      ASSERT_EQ(rve.advance(load(), 0.1).status, MicroStatus::ok);
    std::ostringstream out;
    rve.save(out);
    size_after[k]  = out.str().size();
    steps_after[k] = rve.n_steps();
  }
  ASSERT_GE(steps_after[1], steps_after[0] + 6);
  // Only events (closures, held films: physics, not steps) may add to it.
  EXPECT_LT(size_after[1] - size_after[0], sizeof(StepRecord)) << "a record per micro step";
  std::cout << "[ measured ] state file " << size_after[0] << " bytes after " << steps_after[0]
            << " micro steps, " << size_after[1] << " after " << steps_after[1] << "\n";
}

TEST(GranularRve, UndrainedTangentIsTheSymmetricDeviatoricResponse)
{
  // The undrained tangent's rows held the full sigma' (its mean is the
  // liquid pressure's): asymmetric by 0.45 after 2 s. Now the deviatoric
  // response to dev D: symmetric, PSD, dev sigma' = T e.
  GranularRveParameters p = small_rve();
  p.feeding               = MacroFeeding::undrained;
  GranularRve rve(p);
  MacroOutput out;
  for (unsigned k = 0; k < 8; ++k)
  {
    out = rve.advance(load(), 0.25);
    ASSERT_EQ(out.status, MicroStatus::ok) << out.reason;
  }
  Eigen::Matrix3d T;
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c)
      T(r, c) = out.tangent[r][c];
  EXPECT_LT((T - T.transpose()).norm(), 1e-10 * T.norm()) << "symmetric";
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(T).eigenvalues().minCoeff(), -1e-10 * T.norm());
  const double mean = 0.5 * (out.effective_stress[0] + out.effective_stress[1]);
  const Eigen::Vector3d deviatoric(out.effective_stress[0] - mean, out.effective_stress[1] - mean,
                                   out.effective_stress[2]);
  const Eigen::Vector3d e(4e-3, -1e-3, 2e-3);
  EXPECT_LT((T * e - deviatoric).norm(), 1e-10 * deviatoric.norm());
}
