// `hottear cast` end to end: the Neumann scene through the driver (front.csv
// against the closed form), the files a run leaves, and bad input through the
// command line (non-zero exit, message naming the entry, no result files).
#include <macro/verification/neumann_solution.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace
{
  const std::string scenes = HOTTEAR_MACRO_SCENES;

  struct Result
  {
    int exit_code;
    std::string output;
  };

  Result
  hottear(const std::string &arguments)
  {
    const std::string command = std::string(HOTTEAR_EXECUTABLE) + " cast " + arguments + " 2>&1";
    FILE *pipe                = popen(command.c_str(), "r");
    std::string output;
    std::array<char, 4096> buffer;
    while (fgets(buffer.data(), buffer.size(), pipe) != nullptr)
      output += buffer.data();
    const int status = pclose(pipe);
    return { WEXITSTATUS(status), output };
  }

  TEST(CastCommand, NeumannSceneFrontMatchesTheClosedForm)
  {
    const std::string dir = "cast-neumann";
    std::filesystem::remove_all(dir);
    const Result r = hottear(scenes + "/neumann_slab.prm --output " + dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("*** Output step 10: t = 10 s"), std::string::npos) << r.output;
    for (const char *file : { "front.csv",
                              "probes.csv",
                              "statistics.csv",
                              "energy.csv",
                              "fields.pvd",
                              "fields-00010.pvtu",
                              "solidification_time.pvtu",
                              "parameters_used.prm" })
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
    for (const auto &entry : std::filesystem::directory_iterator(dir))
      EXPECT_NE(entry.path().extension(), ".partial") << entry.path();

    const hottear::macro::verification::NeumannSolution exact(
        2700., 1000., 100., 4e5, 900., 300., 950.);
    std::ifstream front(dir + "/front.csv");
    std::string line;
    std::getline(front, line);
    EXPECT_EQ(line, "time_s,front_m");
    unsigned int n_rows = 0;
    while (std::getline(front, line))
    {
      double t = 0., x = 0.;
      char comma;
      std::istringstream(line) >> t >> comma >> x;
      if (exact.front_position(t) > 0.005)
      {
        EXPECT_NEAR(x, exact.front_position(t), 0.02 * exact.front_position(t)) << "t = " << t;
      }
      ++n_rows;
    }
    EXPECT_EQ(n_rows, 11u);
    std::ifstream statistics(dir + "/statistics.csv");
    std::getline(statistics, line);
    EXPECT_EQ(line.rfind("time_s,last_step_s,steps,", 0), 0u);
  }

  TEST(CastCommand, ValidateAndPrintParameters)
  {
    const Result valid = hottear(scenes + "/casting.prm --validate");
    EXPECT_EQ(valid.exit_code, 0) << valid.output;
    EXPECT_NE(valid.output.find("is valid"), std::string::npos) << valid.output;
    const Result printed = hottear("--print-parameters");
    EXPECT_EQ(printed.exit_code, 0);
    EXPECT_NE(printed.output.find("Solidification path"), std::string::npos);
  }

  void
  expect_failure(const std::string &overrides, const std::string &expected)
  {
    const std::string dir = "cast-bad";
    std::filesystem::remove_all(dir);
    const Result r = hottear(scenes + "/neumann_slab.prm --output " + dir + " " + overrides);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/front.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/front.csv.partial"));
  }

  TEST(CastCommand, BadDensity)
  {
    expect_failure("--set 'Material/Density=-1'", "Material/Density = -1: it must be positive");
  }

  TEST(CastCommand, SolidusAboveLiquidus)
  {
    expect_failure("--set 'Material/Solidus temperature=901'",
                   "Material/Solidus temperature = 901 is not below Material/Liquidus temperature");
  }

  TEST(CastCommand, MissingMeshFile)
  {
    expect_failure("--set 'Geometry/Type=gmsh' --set 'Geometry/Mesh file=missing.msh' --set "
                   "'Boundary conditions/Left type=insulated'",
                   "cannot open the file");
  }

  TEST(CastCommand, ProbeOutsideTheDomain)
  {
    expect_failure("--set 'Output/Probe points=0.2,0.0005'", "Output/Probe points: the point");
  }

  TEST(CastCommand, SolverFailureLeavesNoResults)
  {
    expect_failure("--set 'Time/Maximum steps=5'", "time integration stopped at t = ");
  }
} // namespace

namespace
{
  std::vector<std::vector<double>>
  read_csv(const std::string &file, std::string &header)
  {
    std::ifstream                    in(file);
    std::vector<std::vector<double>> rows;
    std::getline(in, header);
    std::string line;
    while (std::getline(in, line))
      {
        std::vector<double> row;
        std::stringstream   fields(line);
        std::string         field;
        while (std::getline(fields, field, ','))
          row.push_back(std::stod(field));
        rows.push_back(row);
      }
    return rows;
  }

  /**
   * Regression: the casting scene (Scheil path, mould, heat transfer) against
   * its stored probes.csv (tests/macro/scenes/casting.reference): temperatures
   * within 0.05 K and solid fractions within 1e-3, i.e. well above round-off
   * differences between machines and well below any change of the model.
   */
  TEST(CastCommand, CastingSceneMatchesItsReferenceProbes)
  {
    const std::string dir = "cast-casting";
    std::filesystem::remove_all(dir);
    const Result r = hottear(scenes + "/casting.prm --output " + dir +
                             " --set 'Time/End time=240' --set 'Time/Output interval=30' --set "
                             "'Output/Write fields=false'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::string header, reference_header;
    const auto  rows      = read_csv(dir + "/probes.csv", header);
    const auto  reference = read_csv(scenes + "/casting.reference/probes.csv", reference_header);
    ASSERT_EQ(header, reference_header);
    ASSERT_EQ(rows.size(), reference.size());
    for (unsigned int i = 0; i < rows.size(); ++i)
      {
        ASSERT_EQ(rows[i].size(), reference[i].size());
        EXPECT_DOUBLE_EQ(rows[i][0], reference[i][0]);
        // Columns per probe: T, g_s, cooling rate, gradient, isotherm velocity.
        for (unsigned int probe = 0; 1 + 5 * probe < rows[i].size(); ++probe)
          {
            EXPECT_NEAR(rows[i][1 + 5 * probe], reference[i][1 + 5 * probe], 0.05)
              << "t = " << rows[i][0] << ", probe " << probe;
            EXPECT_NEAR(rows[i][2 + 5 * probe], reference[i][2 + 5 * probe], 1e-3)
              << "t = " << rows[i][0] << ", probe " << probe;
          }
      }
  }

  std::string
  read_file(const std::string &path)
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /** statistics.csv without its last column (wall time). */
  std::string
  without_wall_time(const std::string &csv)
  {
    std::istringstream in(csv);
    std::string line, out;
    while (std::getline(in, line))
      out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  }

  // Checkpoint at 60 s of a run that ends there, resumed in a new process to
  // 120 s: every CSV is the uninterrupted run's, byte for byte (the rows
  // are truncated back to the checkpoint and written once).
  TEST(CastCommand, ResumeFromACheckpointEqualsTheUninterruptedRun)
  {
    const std::string common = " --set 'Geometry/Cells across width=2' --set 'Time/Macro step=10'"
                               " --set 'Time/Output interval=20' --set 'Output/Write fields=false'";
    std::filesystem::remove_all("cast-uninterrupted");
    std::filesystem::remove_all("cast-resumed");
    const Result whole = hottear(scenes + "/casting.prm --output cast-uninterrupted" + common +
                                 " --set 'Time/End time=120'");
    ASSERT_EQ(whole.exit_code, 0) << whole.output;
    const Result first = hottear(scenes + "/casting.prm --output cast-resumed" + common +
                                 " --set 'Time/End time=60' --set 'Checkpoint/Interval=60'");
    ASSERT_EQ(first.exit_code, 0) << first.output;
    EXPECT_NE(first.output.find("*** Checkpoint at t = 60 s"), std::string::npos) << first.output;
    const Result second = hottear(scenes + "/casting.prm --output cast-resumed" + common +
                                  " --set 'Time/End time=120' --set 'Checkpoint/Resume=true'");
    ASSERT_EQ(second.exit_code, 0) << second.output;
    EXPECT_NE(second.output.find("*** Resumed from"), std::string::npos) << second.output;
    for (const char *file : { "probes.csv", "energy.csv" })
    {
      const std::string a = read_file(std::string("cast-uninterrupted/") + file);
      EXPECT_FALSE(a.empty()) << file;
      EXPECT_EQ(a, read_file(std::string("cast-resumed/") + file)) << file;
    }
    EXPECT_EQ(without_wall_time(read_file("cast-uninterrupted/statistics.csv")),
              without_wall_time(read_file("cast-resumed/statistics.csv")));
    for (const auto &entry : std::filesystem::directory_iterator("cast-resumed"))
      EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  }

  TEST(CastCommand, ResumeWithoutACheckpointIsRefused)
  {
    std::filesystem::remove_all("cast-no-checkpoint");
    const Result r = hottear(scenes + "/casting.prm --output cast-no-checkpoint --set "
                                      "'Checkpoint/Resume=true' --set 'Time/End time=10'");
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("cast-no-checkpoint/checkpoint/checkpoint.txt is missing or not a "
                            "hottear checkpoint"),
              std::string::npos)
        << r.output;
  }
} // namespace
