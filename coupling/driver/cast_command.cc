// `hottear cast SCENE.prm`: the casting model (thermal history, issue 6).

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <macro/output/thermal_output.h>
#include <macro/thermal/thermal_model.h>
#include <macro/thermal/thermal_parameters.h>
#include <micro/output/atomic_file.h>

#include <coupling/driver/commands.h>
#include <coupling/scene/output_directory.h>
#include <coupling/scene/scene_io.h>

#include <filesystem>
#include <iomanip>
#include <iostream>

namespace hottear::coupling
{
  namespace
  {
    void
    declare_cast_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Output directory",
                        "cast-output",
                        dealii::Patterns::Anything(),
                        "Directory for every file of the run (created if missing).");
      macro::ThermalParameters::declare_parameters(prm);
    }

    template <int dim>
    void
    describe(const macro::ThermalModel<dim> &model, const std::string &origin)
    {
      const auto &p = model.get_parameters();
      std::cout << "hottear cast: scene " << origin << "\n"
                << "*** Geometry: " << p.geometry.type << ", " << dim << "-D, "
                << model.get_triangulation().n_global_active_cells() << " cells, "
                << model.get_dof_handler().n_dofs() << " unknowns, "
                << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) << " rank(s)\n"
                << "*** Material: path " << p.material.solidification_path << ", liquidus "
                << p.material.liquidus_temperature << " K, solidus "
                << p.material.solidus_temperature << " K\n"
                << "*** Time: ARKode DIRK order " << p.time.method_order << ", rtol "
                << p.time.relative_tolerance << ", atol " << p.time.absolute_tolerance << " K, end "
                << p.time.end_time << " s, linear solver " << model.linear_solver_name() << "\n";
    }

    template <int dim>
    int
    run_model(const macro::ThermalParameters &parameters,
              dealii::ParameterHandler &prm,
              const CommandLine &command_line)
    {
      const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      macro::ThermalModel<dim> model(parameters, MPI_COMM_WORLD);
      model.setup();
      if (command_line.validate)
      {
        if (root)
          std::cout << "hottear cast: scene '" << command_line.scene_file << "' is valid ("
                    << model.get_triangulation().n_global_active_cells() << " cells, "
                    << model.get_dof_handler().n_dofs() << " unknowns).\n";
        return 0;
      }
      OutputDirectory output(prm.get("Output directory"));
      if (root)
        describe(model, command_line.scene_file);

      macro::ThermalOutput<dim> writer(model,
                                       [&](const std::string &name) { return output.file(name); });
      unsigned int step = 0;
      model.add_observer(
          [&](const macro::ThermalModel<dim> &m)
          {
            writer.write_step(m);
            const double solid = m.solid_volume();
            const double front =
                m.get_parameters().geometry.type == "slab" ? m.front_position() : -1.;
            const double t_min = m.temperature().min(), t_max = m.temperature().max();
            if (root)
            {
              std::cout << std::setprecision(6) << "*** Output step " << step
                        << ": t = " << m.time() << " s, T in [" << t_min << ", " << t_max
                        << "] K, solid volume " << solid;
              if (front >= 0.)
                std::cout << ", front " << front << " m";
              std::cout << "\n";
              if (command_line.verbose)
                std::cout << "    ARKode: " << m.statistics().summary() << "\n";
            }
            ++step;
          });
      model.run();
      writer.finish(model);
      if (root)
      {
        micro::AtomicFile used(output.file("parameters_used.prm"));
        used.stream() << "# Parameters used by hottear cast (scene " << command_line.scene_file
                      << ")\n"
                      << parameters_as_prm(prm);
        used.commit();
      }
      output.commit();
      if (root)
      {
        std::cout << "*** Done: t = " << model.time() << " s, wall time "
                  << model.statistics().wall_time << " s\n"
                  << "    ARKode: " << model.statistics().summary() << "\n"
                  << "*** Output in " << output.path() << ": " << output.files().size()
                  << " files (fields.pvd, statistics.csv, energy.csv"
                  << (parameters.output.probe_points.empty() ? "" : ", probes.csv")
                  << (parameters.geometry.type == "slab" ? ", front.csv" : "")
                  << ", parameters_used.prm)\n";
      }
      return 0;
    }
  } // namespace

  int
  run_cast(const std::vector<std::string> &arguments)
  {
    const CommandLine command_line = parse_command_line("cast", arguments);
    dealii::ParameterHandler prm;
    declare_cast_parameters(prm);
    if (command_line.print_parameters)
    {
      print_parameters(prm, std::cout, command_line.markdown);
      return 0;
    }
    // deal.II's distributed meshes need MPI (also when run without mpirun).
    int argc     = 1;
    char name[]  = "hottear";
    char *args[] = { name, nullptr };
    char **argv  = args;
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

    read_scene(prm, command_line);
    macro::ThermalParameters parameters;
    parameters.parse_parameters(prm);
    // A relative mesh file is relative to the scene file, as a user reads it.
    auto &mesh_file = parameters.geometry.mesh_file;
    if (!mesh_file.empty() && std::filesystem::path(mesh_file).is_relative())
      mesh_file = (std::filesystem::path(command_line.scene_file).parent_path() / mesh_file)
                      .lexically_normal()
                      .string();
    if (parameters.geometry.dimension == 3)
      return run_model<3>(parameters, prm, command_line);
    return run_model<2>(parameters, prm, command_line);
  }
} // namespace hottear::coupling
