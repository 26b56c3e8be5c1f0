#include <micro/base/exceptions.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <coupling/rve/tension_steps.h>
#include <coupling/scene/scene_io.h>

namespace hottear::coupling
{
  bool
  png_converter_available()
  {
    static const bool available = std::system("command -v rsvg-convert >/dev/null 2>&1") == 0;
    return available;
  }

  bool
  try_png(const std::string &svg, const std::string &png)
  {
    if (!png_converter_available())
      return false;
    const std::string command = "rsvg-convert -o '" + png + ".partial' '" + svg +
                                "' >/dev/null 2>&1 && mv '" + png + ".partial' '" + png + "'";
    return std::system(command.c_str()) == 0;
  }

  TensionStepWriter::TensionStepWriter(const RveScene &scene,
                                       const micro::Topology &topology,
                                       OutputDirectory &output,
                                       const bool ideal_feeding,
                                       const std::string &suffix)
      : scene(scene), topology(topology), output(output), ideal_feeding(ideal_feeding),
        directory("steps" + suffix + "/"), pvd_name("steps" + suffix + ".pvd"),
        pores(topology.n_channels(), 0)
  {
    std::error_code error;
    std::filesystem::create_directories(output.path() + "/" + directory, error);
    if (error)
      throw SceneError("Output/Save every: cannot create " + output.path() + "/" + directory +
                       " (" + error.message() + ").");
    if (scene.step_png && !png_converter_available())
      std::cout << "    note: Output/Step pictures asks for png, but rsvg-convert is not installed "
                   "(Debian: librsvg2-bin): no PNG files\n";
  }

  void
  TensionStepWriter::observe(const micro::TensionStep &step)
  {
    if (step.step == 0 || step.step % scene.save_every == 0)
    {
      save(step.step,
           step.strain,
           step.record.effective_stress_xx,
           step.state,
           step.solution,
           step.solid);
      pending.reset();
      return;
    }
    // It may be the last step: keep a copy (cheap next to the solve that made it).
    Kept &kept    = pending.emplace();
    kept.step     = step.step;
    kept.strain   = step.strain;
    kept.stress   = step.record.effective_stress_xx;
    kept.state    = step.state;
    kept.solution = step.solution;
    kept.solid    = step.solid;
  }

  void
  TensionStepWriter::finish()
  {
    if (pending && pending->step != last_saved_step)
      save(pending->step,
           pending->strain,
           pending->stress,
           pending->state,
           pending->solution,
           pending->solid);
    pending.reset();
  }

  void
  TensionStepWriter::save(const unsigned step,
                          const double strain,
                          const double stress,
                          const micro::NetworkState &state,
                          const micro::NetworkSolution &solution,
                          const micro::SolidState &solid)
  {
    std::ostringstream number;
    number << std::setw(6) << std::setfill('0') << step;
    const std::string base = directory + "step_" + number.str();
    // The pores of the step drawn (the state's flags; none before the first).
    if (state.pore.empty())
      std::fill(pores.begin(), pores.end(), 0);
    else
      pores = state.pore;
    const micro::StepView view{ topology, solid, state, solution, pores };
    if (scene.step_svg || scene.step_png)
    {
      micro::StepPictureOptions options;
      std::ostringstream caption;
      caption.precision(4);
      caption << "Step " << step << ", strain " << 100 * strain << " %, effective stress_xx "
              << stress << " Pa, " << (ideal_feeding ? "ideal feeding" : "no feeding");
      options.caption             = caption.str();
      options.draw_initial_grains = scene.initial_grains;
      // The SVG is the PNG's source: without svg it is written aside and removed.
      const std::string svg =
          scene.step_svg ? output.file(base + ".svg") : output.path() + "/" + base + ".tmp.svg";
      micro::write_step_svg(view, svg, options);
      if (scene.step_png)
      {
        const std::string png = output.file(base + ".png");
        try_png(svg, png);
      }
      if (!scene.step_svg)
        std::remove(svg.c_str());
    }
    if (scene.step_vtu)
    {
      const std::string grains   = directory + "grains_" + number.str() + ".vtu";
      const std::string channels = directory + "channels_" + number.str() + ".vtu";
      micro::write_step_grains_vtu(view, output.file(grains));
      micro::write_step_channels_vtu(view, output.file(channels));
      series.add(strain, { grains, channels });
      // Rewritten after every step: an interrupted run still has a readable series.
      const std::string pvd = output.path() + "/" + pvd_name;
      series.write(pvd);
      if (series.size() == 1)
        output.file(pvd_name);
    }
    ++saved;
    last_saved_step = step;
  }
} // namespace hottear::coupling
