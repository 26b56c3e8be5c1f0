// Checkpoint to disk, resume in a new process (issue 11): two ctest cases
// run one after the other (fixture): the first writes a checkpoint at
// t = 100 s and the uninterrupted state at 200 s, the second, another
// process, loads the checkpoint, continues to 200 s and compares bit for bit.
#include <macro/base/exceptions.h>
#include <macro/output/checkpoint.h>
#include <macro/thermal/thermal_model.h>

#include <gtest/gtest.h>

#include "step_compare.h"
#include "test_scenes.h"

#include <filesystem>

namespace
{
  using namespace hottear::macro;

  const std::string directory = "checkpoint-test";

  ThermalParameters
  scene()
  {
    ThermalParameters p = test_scenes::scheil_casting(2, 200.);
    p.time.macro_step   = 10.;
    return p;
  }

  std::vector<CheckpointComponent>
  components(ThermalModel<2> &model)
  {
    return { { "thermal",
               [&](std::ostream &out) { model.save_state().write(out); },
               [&](std::istream &in)
               {
                 ThermalState state = model.save_state();
                 state.read(in);
                 model.restore_state(state);
               } } };
  }

  TEST(Checkpoint, WriteHalfwayAndUninterrupted)
  {
    std::filesystem::remove_all(directory);
    ThermalModel<2> model(scene(), MPI_COMM_WORLD);
    model.setup();
    const auto parts = components(model);
    for (unsigned int k = 1; k <= 20; ++k)
    {
      model.advance_to(10. * k);
      if (k == 10)
        write_checkpoint(directory + "/at-100s", model.time(), parts, MPI_COMM_WORLD);
    }
    write_checkpoint(directory + "/uninterrupted", model.time(), parts, MPI_COMM_WORLD);
    EXPECT_TRUE(std::filesystem::exists(directory + "/at-100s/checkpoint.txt"));
    EXPECT_FALSE(std::filesystem::exists(directory + "/at-100s.new"));
  }

  TEST(Checkpoint, ResumeInANewProcessEqualsUninterrupted)
  {
    ThermalModel<2> resumed(scene(), MPI_COMM_WORLD);
    resumed.setup();
    const double t = read_checkpoint(directory + "/at-100s", components(resumed), MPI_COMM_WORLD);
    ASSERT_EQ(t, 100.);
    ASSERT_EQ(resumed.time(), 100.);
    for (unsigned int k = 11; k <= 20; ++k)
      resumed.advance_to(10. * k);

    ThermalModel<2> reference(scene(), MPI_COMM_WORLD);
    reference.setup();
    ASSERT_EQ(read_checkpoint(directory + "/uninterrupted", components(reference), MPI_COMM_WORLD),
              200.);
    EXPECT_EQ(test_scenes::n_bitwise_differences(resumed.save_state(), reference.save_state()), 0u);
    EXPECT_EQ(test_scenes::n_bitwise_differences(resumed.temperature(), reference.temperature()),
              0u);
  }

  TEST(Checkpoint, WrongComponentsOrTruncatedFilesAreRefused)
  {
    ThermalModel<2> model(scene(), MPI_COMM_WORLD);
    model.setup();
    model.advance_to(10.);
    const std::string dir = directory + "/bad";
    write_checkpoint(dir, model.time(), components(model), MPI_COMM_WORLD);
    auto others = components(model);
    others[0].name = "mechanics";
    try
    {
      read_checkpoint(dir, others, MPI_COMM_WORLD);
      FAIL() << "a checkpoint with other components was accepted";
    }
    catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("holds the components thermal, this run needs "
                                           "mechanics"),
                std::string::npos)
          << e.what();
    }
    std::filesystem::resize_file(dir + "/thermal.0.bin", 100);
    try
    {
      read_checkpoint(dir, components(model), MPI_COMM_WORLD);
      FAIL() << "a truncated checkpoint was accepted";
    }
    catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("thermal.0.bin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("ends early"), std::string::npos) << e.what();
    }
  }
} // namespace
