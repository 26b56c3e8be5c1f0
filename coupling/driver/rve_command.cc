// `hottear rve` and `hottear demo`: one standalone RVE.

#include <deal.II/base/parameter_handler.h>

#include <micro/output/atomic_file.h>
#include <micro/output/network_tables.h>
#include <micro/output/rve_pictures.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <coupling/driver/commands.h>
#include <coupling/rve/rve_scene.h>
#include <coupling/scene/output_directory.h>
#include <coupling/scene/scene_io.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace hottear::coupling
{
  namespace
  {
    /** The embedded default of `hottear demo`: the source paper's 200-grain RVE at gs = 0.92. */
    const char *const demo_scene =
        R"(# hottear demo: 200-grain RVE, D_av = 100 um, uniform gs = 0.92
set Output directory = demo-output
subsection Microstructure
  set Number of grains    = 200
  set Mean grain diameter = 100e-6
  set Seed                = 1
  set Boundary            = box
end
subsection Solidification
  set Model          = uniform
  set Solid fraction = 0.92
end
)";

    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /** Converts the SVG to PNG when rsvg-convert is installed (optional; never an error). */
    bool
    try_png(const std::string &svg, const std::string &png)
    {
      if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0)
        return false;
      const std::string command = "rsvg-convert -o '" + png + ".partial' '" + svg +
                                  "' >/dev/null 2>&1 && mv '" + png + ".partial' '" + png + "'";
      return std::system(command.c_str()) == 0;
    }

    void
    write_summary(const micro::Topology &topology,
                  const micro::SolidState &state,
                  const RveScene &scene,
                  const double tessellation_s,
                  const std::string &file_name)
    {
      unsigned n_multiple = 0;
      for (const auto &v : topology.vertices)
        if (v.sides == 0 && v.n_grains > 3)
          ++n_multiple;
      micro::AtomicFile file(file_name);
      auto &out = file.stream();
      out.precision(15);
      out << "{\n"
          << "  \"n_grains\": " << topology.n_grains() << ",\n"
          << "  \"n_vertices\": " << topology.n_vertices() << ",\n"
          << "  \"n_channels\": " << topology.n_channels() << ",\n"
          << "  \"n_boundary_faces\": " << topology.n_boundary_faces() << ",\n"
          << "  \"n_vertices_of_4plus_grains\": " << n_multiple << ",\n"
          << "  \"euler_characteristic\": " << micro::euler_characteristic(topology) << ",\n"
          << "  \"boundary\": \""
          << (topology.boundary == micro::BoundaryKind::box ? "box" : "periodic") << "\",\n"
          << "  \"box_width_m\": " << topology.box.width << ",\n"
          << "  \"box_height_m\": " << topology.box.height << ",\n"
          << "  \"solidification_model\": \"" << scene.model << "\",\n"
          << "  \"solid_fraction\": " << micro::solid_fraction(topology, state) << ",\n"
          << "  \"tessellation_time_s\": " << tessellation_s << "\n"
          << "}\n";
      file.commit();
    }

    int
    run_scene(dealii::ParameterHandler &prm,
              const CommandLine &command_line,
              const std::string &origin)
    {
      const auto start = Clock::now();
      RveScene scene   = parse_rve_scene(prm, origin);
      // A relative nuclei file is relative to the scene file, as a user reads it.
      if (!scene.nuclei_file.empty() && !command_line.scene_file.empty() &&
          std::filesystem::path(scene.nuclei_file).is_relative())
        scene.nuclei_file =
            (std::filesystem::path(command_line.scene_file).parent_path() / scene.nuclei_file)
                .lexically_normal()
                .string();
      // Fail on bad nuclei before creating anything.
      const micro::Nuclei nuclei = make_nuclei(scene);
      if (command_line.validate)
      {
        // The tessellation is cheap and finds what the entries alone cannot
        // (a periodic RVE too small for one sheet, nuclei too close).
        const micro::Topology topology =
            micro::tessellate(nuclei, scene.boundary, scene.tessellation);
        micro::uniform_solid_state(topology, scene.solid_fraction);
        std::cout << "hottear " << command_line.command << ": scene '" << origin << "' is valid ("
                  << nuclei.n_nuclei() << " nuclei, " << topology.n_channels() << " channels).\n";
        return 0;
      }
      OutputDirectory output(scene.output_directory);

      std::cout << "hottear " << command_line.command << ": scene " << origin << "\n";
      std::cout << std::setprecision(4);
      std::cout << "*** Microstructure: " << nuclei.n_nuclei() << " nuclei, box "
                << nuclei.box.width << " x " << nuclei.box.height << " m, boundary "
                << (scene.boundary == micro::BoundaryKind::box ? "box" : "periodic") << "\n";
      const auto t_tessellation = Clock::now();
      const micro::Topology topology =
          micro::tessellate(nuclei, scene.boundary, scene.tessellation);
      const double tessellation_s = seconds_since(t_tessellation);
      std::cout << "    tessellation: " << topology.n_vertices() << " vertices, "
                << topology.n_channels() << " channels, " << topology.n_boundary_faces()
                << " boundary faces, V - E + F = " << micro::euler_characteristic(topology) << "\n";

      const micro::SolidState state = micro::uniform_solid_state(topology, scene.solid_fraction);
      std::cout << "*** Solid: " << scene.model << ", RVE solid fraction "
                << micro::solid_fraction(topology, state) << "\n";

      const auto t_output = Clock::now();
      micro::write_grains_csv(topology, output.file("grains.csv"));
      micro::write_vertices_csv(topology, output.file("vertices.csv"));
      micro::write_channels_csv(topology, state, output.file("channels.csv"));
      micro::write_boundary_faces_csv(topology, output.file("boundary_faces.csv"));
      if (scene.pictures)
      {
        micro::SvgOptions options;
        options.label_grains  = scene.label_grains;
        const std::string svg = output.file("rve.svg");
        micro::write_svg(topology, state, svg, options);
        const std::string png = output.file("rve.png");
        try_png(svg, png);
        micro::write_vtu(topology, state, output.file("rve.vtu"));
      }
      write_summary(topology, state, scene, tessellation_s, output.file("summary.json"));
      {
        micro::AtomicFile used(output.file("parameters_used.prm"));
        used.stream() << "# Parameters used by hottear " << command_line.command << " (scene "
                      << origin << ")\n"
                      << parameters_as_prm(prm);
        used.commit();
      }
      output.commit();

      std::cout << "*** Output in " << output.path() << ":";
      for (const auto &f : output.files())
        if (std::ifstream(output.path() + "/" + f).good())
          std::cout << " " << f;
      std::cout << "\n";
      if (command_line.verbose)
        std::cout << "    timers: tessellation " << tessellation_s << " s, output "
                  << seconds_since(t_output) << " s, total " << seconds_since(start) << " s\n";
      return 0;
    }
  } // namespace

  int
  run_rve(const std::vector<std::string> &arguments)
  {
    const CommandLine command_line = parse_command_line("rve", arguments);
    dealii::ParameterHandler prm;
    declare_rve_parameters(prm);
    if (command_line.print_parameters)
    {
      print_parameters(prm, std::cout, command_line.markdown);
      return 0;
    }
    read_scene(prm, command_line);
    return run_scene(prm, command_line, command_line.scene_file);
  }

  int
  run_demo(const std::vector<std::string> &arguments)
  {
    const CommandLine command_line = parse_command_line("demo", arguments, true);
    dealii::ParameterHandler prm;
    declare_rve_parameters(prm);
    if (!command_line.scene_file.empty())
      throw SceneError("hottear demo runs its embedded scene; use 'hottear rve " +
                       command_line.scene_file + "' for a scene file.");
    if (command_line.print_parameters)
    {
      std::cout << demo_scene;
      return 0;
    }
    read_scene_text(prm, demo_scene, "embedded demo scene", command_line);
    return run_scene(prm, command_line, "embedded demo scene");
  }
} // namespace hottear::coupling
