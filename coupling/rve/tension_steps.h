#pragma once

#include <micro/mechanics/load_cases.h>
#include <micro/output/step_pictures.h>
#include <micro/output/step_vtu.h>

#include <optional>
#include <string>

#include <coupling/rve/rve_scene.h>
#include <coupling/scene/output_directory.h>

namespace hottear::coupling
{
  /**
   * Converts @p svg to @p png with rsvg-convert when it is installed
   * (optional: false, never an error, without it). The PNG appears only
   * when complete.
   */
  bool
  try_png(const std::string &svg, const std::string &png);

  /** Is rsvg-convert installed (looked up once)? */
  bool
  png_converter_available();

  /**
   * The per-step pictures of a tension run (Output/Save every, Output/Step
   * pictures): observe() is the tension test's observer; it saves the
   * first step, every N-th and, through finish(), the last. Files go to
   * stepsSUFFIX/ in the output directory (step_NNNNNN.svg/.png,
   * grains_NNNNNN.vtu, channels_NNNNNN.vtu) and the series stepsSUFFIX.pvd.
   */
  class TensionStepWriter
  {
  public:
    TensionStepWriter(const RveScene &scene,
                      const micro::Topology &topology,
                      OutputDirectory &output,
                      bool ideal_feeding,
                      const std::string &suffix = "");

    void
    observe(const micro::TensionStep &step);

    /** Saves the last step seen if it was not saved yet. */
    void
    finish();

    unsigned
    n_saved() const
    {
      return saved;
    }

    /** Where the step files go, relative to the output directory ("steps/"). */
    const std::string &
    folder() const
    {
      return directory;
    }

  private:
    /** A copy of a step that may turn out to be the last. */
    struct Kept
    {
      unsigned step = 0;
      double strain = 0, stress = 0;
      micro::NetworkState state;
      micro::NetworkSolution solution;
      micro::SolidState solid;
    };

    void
    save(unsigned step,
         double strain,
         double stress,
         const micro::NetworkState &state,
         const micro::NetworkSolution &solution,
         const micro::SolidState &solid);

    const RveScene &scene;
    const micro::Topology &topology;
    OutputDirectory &output;
    bool ideal_feeding;
    std::string directory, pvd_name;
    micro::PvdSeries series;
    std::optional<Kept> pending;
    unsigned saved           = 0;
    unsigned last_saved_step = static_cast<unsigned>(-1);
    /** Pore flags of the step being saved (from its state; all 0 before the first pore). */
    std::vector<char> pores;
  };
} // namespace hottear::coupling
