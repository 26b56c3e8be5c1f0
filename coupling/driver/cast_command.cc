// `hottear cast SCENE.prm`: the casting model (thermal history, issue 6;
// with Mechanics/Enabled, the staggered mechanics, feeding and criteria,
// issue 13).

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

#include <macro/base/exceptions.h>
#include <macro/material/tabulated_path.h>
#include <macro/feeding/feeding_parameters.h>
#include <macro/mechanics/mechanics_parameters.h>
#include <macro/mechanics/staggered_casting.h>
#include <macro/output/checkpoint.h>
#include <macro/output/mechanics_output.h>
#include <macro/output/thermal_output.h>
#include <macro/thermal/thermal_model.h>
#include <macro/thermal/thermal_parameters.h>
#include <micro/output/atomic_file.h>

#include <coupling/casting/coupled_casting.h>
#include <coupling/casting/coupling_output.h>
#include <coupling/casting/coupling_parameters.h>
#include <coupling/casting/coupling_setup.h>
#include <coupling/driver/commands.h>
#include <coupling/scene/output_directory.h>
#include <coupling/scene/scene_io.h>
#include <coupling/solidification/micro_path.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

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
      macro::MechanicsParameters::declare_parameters(prm);
      macro::FeedingParameters::declare_parameters(prm);
      MicroPathParameters::declare_parameters(prm);
      CouplingParameters::declare_parameters(prm);
      prm.enter_subsection("Checkpoint");
      prm.declare_entry("Interval",
                        "0",
                        dealii::Patterns::Double(0.),
                        "Simulated time (s) between checkpoints, written to OUTPUT/checkpoint "
                        "(a multiple of Time/Macro step); 0 = none");
      prm.declare_entry("Resume",
                        "false",
                        dealii::Patterns::Bool(),
                        "Continue the run in Output directory from its checkpoint: the "
                        "result is the uninterrupted run's, bit for bit (same number of ranks); "
                        "`hottear cast SCENE --resume DIR` sets it and Output directory = DIR");
      prm.leave_subsection();
    }

    struct CheckpointSettings
    {
      double interval = 0.;
      bool resume     = false;
    };

    CheckpointSettings
    parse_checkpoint(dealii::ParameterHandler &prm, const double macro_step)
    {
      CheckpointSettings c;
      prm.enter_subsection("Checkpoint");
      c.interval = prm.get_double("Interval");
      c.resume   = prm.get_bool("Resume");
      prm.leave_subsection();
      if (c.interval > 0.)
      {
        const double ratio = c.interval / macro_step;
        if (ratio < 1. - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
          throw macro::InputError("Checkpoint/Interval = " + std::to_string(c.interval) +
                                  " s is not a multiple of the macro step " +
                                  std::to_string(macro_step) +
                                  " s (set Time/Macro step: checkpoints are taken at macro-step boundaries; 0 means one piece to End time)");
      }
      return c;
    }

    /**
     * The staggered mechanics takes one step per macro step and writes its
     * output at macro-step boundaries: refuse a macro step of 0 (one step
     * from 0 to End time, a silent 600 s mechanics step) and an output
     * interval that is not a whole number of macro steps (it was rounded).
     */
    void
    check_mechanics_steps(const macro::ThermalParameters::Time &time)
    {
      std::ostringstream s;
      if (!(time.macro_step > 0.))
        s << "Mechanics/Enabled = true needs Time/Macro step > 0 (the mechanics takes one step "
             "per macro step; 0 would be one step from 0 to End time = "
          << time.end_time << " s)";
      else
      {
        const double ratio = time.output_interval / time.macro_step;
        if (ratio < 1. - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
          s << "Time/Output interval = " << time.output_interval
            << " s is not a multiple of Time/Macro step = " << time.macro_step
            << " s (with Mechanics/Enabled = true the output is written at macro-step "
               "boundaries)";
      }
      if (!s.str().empty())
        throw macro::InputError(s.str());
    }

    /** The micro path of the scene (Material/Solidification path = micro), as a model takes it. */
    struct MicroPath
    {
      MicroPathParameters parameters;
      MicroPathResult result;
      std::unique_ptr<macro::TabulatedPath> table;
    };

    MicroPath
    compute_path(const macro::ThermalParameters &parameters,
                 dealii::ParameterHandler &prm,
                 const bool root)
    {
      MicroPath path;
      path.parameters.parse_parameters(prm);
      check_micro_path(parameters.material, path.parameters);
      if (root)
        std::cout << "*** Micro path: cooling an RVE of " << path.parameters.n_grains
                  << " grains at " << path.parameters.cooling_rate << " K/s with micro ..."
                  << std::endl;
      path.result = compute_micro_path(parameters.material, path.parameters);
      path.table  = make_micro_path(path.result, parameters.material);
      if (root)
        std::cout << "    " << path.result.n_grains << " grains, " << path.result.n_channels
                  << " channels, " << path.result.n_boundary_faces << " boundary faces; "
                  << path.result.n_steps << " cooling steps of " << path.parameters.temperature_step
                  << " K in " << std::setprecision(3) << path.result.wall_seconds << " s\n"
                  << "    table: " << path.table->points().size() << " rows, liquidus "
                  << std::setprecision(6) << path.table->liquidus() << " K, solidus "
                  << path.table->solidus() << " K, ";
      if (root && path.result.eutectic_fraction > 0.)
        std::cout << "eutectic fraction " << path.result.eutectic_fraction << " released over ["
                  << parameters.material.solidus_temperature << ", "
                  << parameters.material.solidus_temperature + parameters.material.eutectic_interval
                  << "] K\n";
      else if (root)
        std::cout << "no eutectic (the RVE is solid above Material/Solidus temperature)\n";
      return path;
    }

    /**
     * The cooling rate through the freezing range met by the casting's metal
     * nodes, (T_l - T_s) / (t_s - t_l), over the nodes that solidified: what
     * Micro path/Cooling rate should be close to. {min, mean, max, count}.
     */
    template <int dim>
    std::array<double, 4>
    freezing_range_cooling_rates(const macro::ThermalModel<dim> &model)
    {
      const auto &liquidus_time = model.solidification_time(true);
      const auto &solidus_time  = model.solidification_time(false);
      const double range =
          model.solidification_path().liquidus() - model.solidification_path().solidus();
      double low = std::numeric_limits<double>::max(), high = 0., sum = 0., count = 0.;
      for (const auto i : liquidus_time.locally_owned_elements())
      {
        const double t_l = liquidus_time(i), t_s = solidus_time(i);
        if (t_l >= 0. && t_s > t_l)
        {
          const double rate = range / (t_s - t_l);
          low               = std::min(low, rate);
          high              = std::max(high, rate);
          sum += rate;
          count += 1.;
        }
      }
      const MPI_Comm comm = MPI_COMM_WORLD;
      return { { dealii::Utilities::MPI::min(low, comm),
                 dealii::Utilities::MPI::sum(sum, comm) /
                     std::max(1., dealii::Utilities::MPI::sum(count, comm)),
                 dealii::Utilities::MPI::max(high, comm),
                 dealii::Utilities::MPI::sum(count, comm) } };
    }

    template <int dim>
    void
    describe(const macro::ThermalModel<dim> &model)
    {
      const auto &p = model.get_parameters();
      std::cout << "*** Geometry: " << p.geometry.type << ", " << dim << "-D, "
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

    /** What the staggered loop writes and reports besides the thermal writer. */
    template <int dim> struct StaggeredExtras
    {
      CoupledCasting<dim> *coupled        = nullptr;
      CouplingOutput<dim> *coupling_output = nullptr;
      /** Called at every checkpoint time (a multiple of Checkpoint/Interval). */
      std::function<void(double)> checkpoint;
      double checkpoint_interval = 0.;
    };

    /** The coupled run's progress line and the events since the last one. */
    template <int dim>
    void
    report_coupling(const CoupledCasting<dim> &coupled,
                    const double t,
                    const double t_start,
                    const double end_time,
                    const double wall,
                    std::size_t &events_shown)
    {
      const auto &points = coupled.points();
      unsigned int failed = 0, torn = 0;
      for (const auto &p : points)
      {
        failed += p.failed;
        torn += p.status == "torn";
      }
      const double left = t > t_start ? wall / (t - t_start) * (end_time - t) : 0.;
      std::cout << std::setprecision(6) << "    coupling: t = " << t << " s, macro step "
                << coupled.n_macro_steps << ", " << coupled.n_rve_steps() << " RVE steps, "
                << points.size() << " points (" << torn << " torn, " << failed
                << " failed), estimated " << std::setprecision(3) << left << " s left\n";
      for (; events_shown < coupled.events().size(); ++events_shown)
      {
        const auto &e = coupled.events()[events_shown];
        std::cout << "    event: t = " << std::setprecision(6) << e.time << " s, point "
                  << e.point << ": " << e.reason << " -> " << e.action << "\n";
      }
    }

    /**
     * The macro-step loop of run_from_current_state() with the mechanics,
     * feeding and criteria staggered on every step (StaggeredCasting, and
     * the RVEs through its StepCheck when coupled), the writer and @p report
     * at every output time, checkpoints at every Checkpoint/Interval.
     */
    template <int dim, typename Report>
    void
    run_staggered(macro::StaggeredCasting<dim> &casting,
                  macro::ThermalModel<dim> &model,
                  macro::ThermalOutput<dim> &writer,
                  const Report &report,
                  const StaggeredExtras<dim> &extras,
                  const bool root)
    {
      const auto &time               = model.get_parameters().time;
      const double step              = model.macro_step();
      const unsigned long per_output = std::max(1l, std::lround(time.output_interval / step));
      const long per_checkpoint =
          extras.checkpoint_interval > 0. ? std::lround(extras.checkpoint_interval / step) : 0;
      const double t_start = model.time();
      const auto wall_start = std::chrono::steady_clock::now();
      std::size_t events_shown = extras.coupled ? extras.coupled->events().size() : 0;
      for (unsigned long k = std::lround(model.time() / step) + 1; model.time() < time.end_time;
           ++k)
      {
        const bool last     = k * step >= time.end_time * (1. - 1e-12);
        const double t_next = last ? time.end_time : k * step;
        casting.advance_to(t_next);
        if (last || k % per_output == 0)
        {
          writer.write_step(model);
          if (extras.coupling_output)
            extras.coupling_output->write_step(model.time());
          report(model);
          const auto [brittle, where] = casting.mechanics().largest_brittle_strain();
          const auto &statistics      = casting.mechanics().statistics();
          if (root)
          {
            std::cout << "    mechanics: " << casting.n_steps() << " steps, " << casting.n_cuts()
                      << " cut, " << statistics.n_newton_iterations
                      << " Newton iterations; largest brittle-range strain " << brittle
                      << " at (" << where << ")";
            if (const auto *feeding = casting.feeding())
              std::cout << "; feeding: " << feeding->n_cut_off_nodes()
                        << " nodes cut off from the feeder";
            std::cout << "\n";
            if (extras.coupled)
              report_coupling(*extras.coupled,
                              model.time(),
                              t_start,
                              time.end_time,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                            wall_start)
                                  .count(),
                              events_shown);
          }
        }
        if (per_checkpoint > 0 && (last || static_cast<long>(k) % per_checkpoint == 0))
          extras.checkpoint(model.time());
      }
    }

    /**
     * The entries a checkpoint must have been written with: every entry of
     * the scene that can change a result, i.e. all but Time/End time, the
     * Output/* and Checkpoint/* entries and Coupling/Threads (bitwise
     * neutral). Resuming with another value is refused naming the entry.
     */
    std::vector<std::pair<std::string, std::string>>
    checkpoint_settings(dealii::ParameterHandler &prm)
    {
      std::ostringstream all;
      prm.print_parameters(all, dealii::ParameterHandler::ShortPRM);
      std::vector<std::pair<std::string, std::string>> settings;
      std::vector<std::string> path;
      std::istringstream in(all.str());
      for (std::string line; std::getline(in, line);)
      {
        const auto first = line.find_first_not_of(" \t");
        if (first == std::string::npos)
          continue;
        line = line.substr(first);
        if (line.rfind("subsection ", 0) == 0)
          path.push_back(line.substr(11));
        else if (line == "end" && !path.empty())
          path.pop_back();
        else if (line.rfind("set ", 0) == 0)
        {
          const auto eq = line.find(" = ");
          std::string entry;
          for (const auto &section : path)
            entry += section + "/";
          std::string name = line.substr(4, eq == std::string::npos ? std::string::npos : eq - 4);
          name.erase(name.find_last_not_of(' ') + 1); // ShortPRM aligns the " = "
          entry += name;
          const std::string value = eq == std::string::npos ? "" : line.substr(eq + 3);
          // Output/*, Output directory, Checkpoint/*: where and what is written.
          if (entry == "Time/End time" || entry.rfind("Output", 0) == 0 ||
              entry.rfind("Checkpoint", 0) == 0 || entry == "Coupling/Threads")
            continue;
          settings.emplace_back(entry, value);
        }
      }
      return settings;
    }

    /**
     * The end of a run: parameters_used.prm, path.csv, the cooling-rate
     * report of a micro path, the output directory committed, the final
     * screen lines (with the coupling's critical point). Collective.
     */
    template <int dim>
    void
    finish_run(dealii::ParameterHandler &prm,
               const CommandLine &command_line,
               const macro::ThermalModel<dim> &model,
               OutputDirectory &output,
               const MicroPath *micro_path,
               const CoupledCasting<dim> *coupled,
               const CouplingOutput<dim> *coupling_output)
    {
      const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      const auto &parameters = model.get_parameters();
      if (root)
      {
        micro::AtomicFile used(output.file("parameters_used.prm"));
        used.stream() << "# Parameters used by hottear cast (scene " << command_line.scene_file
                      << ")\n"
                      << parameters_as_prm(prm);
        used.commit();
        if (micro_path)
        {
          micro::AtomicFile table(output.file("path.csv"));
          write_path_csv(*micro_path->table, table.stream());
          table.commit();
        }
      }
      if (micro_path)
      {
        const auto [low, mean, high, count] = freezing_range_cooling_rates(model);
        if (root)
        {
          std::cout << "*** Micro path computed at " << micro_path->parameters.cooling_rate
                    << " K/s; ";
          if (count > 0.)
            std::cout << "the casting's cooling rate through the freezing range: mean " << mean
                      << " K/s, range [" << low << ", " << high << "] K/s over " << count
                      << " solidified nodes\n";
          else
            std::cout << "no node has solidified yet\n";
        }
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
                  << (micro_path ? ", path.csv" : "") << ", parameters_used.prm)\n";
        if (coupled)
          std::cout << "*** Coupling (" << coupled->get_parameters().mode << ", "
                    << coupled->points().size() << " points, " << coupled->n_rve_steps()
                    << " RVE steps, " << coupled->n_cuts << " cuts, "
                    << coupled->events().size() << " events): points.csv, events.csv, "
                    << "risk.pvd, summary.json\n"
                    << "    critical point: " << coupling_output->critical_point_text() << "\n";
      }
    }

    /**
     * The checkpoint's components, the same list in every run (absent
     * models write nothing): the settings first, so that a resume with other
     * settings is refused naming the entry before anything else is read.
     * The objects must outlive the components.
     */
    template <int dim>
    std::vector<macro::CheckpointComponent>
    checkpoint_components(const std::vector<std::pair<std::string, std::string>> &settings,
                          macro::ThermalModel<dim> &model,
                          macro::ThermalOutput<dim> &writer,
                          macro::StaggeredCasting<dim> *casting,
                          CoupledCasting<dim> *coupled,
                          CouplingOutput<dim> *coupling_output)
    {
      return {
        { "settings",
          [settings](std::ostream &out)
          {
            for (const auto &[entry, value] : settings)
              out << entry << '\n' << value << '\n';
          },
          [settings](std::istream &in)
          {
            std::string entry, value;
            for (const auto &[expected_entry, expected_value] : settings)
            {
              std::getline(in, entry);
              std::getline(in, value);
              if (entry != expected_entry)
                throw macro::InputError("the checkpoint has no entry " + expected_entry +
                                        " (written by another version)");
              if (value != expected_value)
                throw macro::InputError("it was written with " + entry + " = " + value +
                                        ", this run has " + entry + " = " + expected_value +
                                        ": resume with the same setting");
            }
          } },
        { "thermal",
          [&model](std::ostream &out) { model.save_state().write(out); },
          [&model](std::istream &in)
          {
            macro::ThermalState state = model.save_state();
            state.read(in);
            model.restore_state(state);
          } },
        { "output",
          [&writer](std::ostream &out) { writer.save(out); },
          [&writer](std::istream &in) { writer.load(in); } },
        { "mechanics",
          [casting](std::ostream &out)
          {
            if (casting)
              casting->save(out);
          },
          [casting](std::istream &in)
          {
            if (casting)
              casting->load(in);
          } },
        { "coupling",
          [coupled, coupling_output](std::ostream &out)
          {
            if (coupled)
            {
              coupled->save(out);
              coupling_output->save(out);
            }
          },
          [coupled, coupling_output](std::istream &in)
          {
            if (coupled)
            {
              coupled->load(in);
              coupling_output->load(in);
            }
          } }
      };
    }

    template <int dim>
    int
    run_model(const macro::ThermalParameters &parameters,
              dealii::ParameterHandler &prm,
              const CommandLine &command_line)
    {
      const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      if (root && !command_line.validate)
        std::cout << "hottear cast: scene " << command_line.scene_file << "\n";
      // Every rank computes the same micro path (same seed): cheaper than
      // broadcasting the table, and no rank waits.
      std::optional<MicroPath> micro_path;
      if (parameters.material.solidification_path == "micro")
        micro_path.emplace(compute_path(parameters, prm, root && !command_line.validate));
      macro::ThermalModel<dim> model =
          micro_path
              ? macro::ThermalModel<dim>(parameters,
                                         MPI_COMM_WORLD,
                                         std::make_unique<macro::TabulatedPath>(*micro_path->table))
              : macro::ThermalModel<dim>(parameters, MPI_COMM_WORLD);
      model.setup();
      // Mechanics, feeding and criteria (their checks run in --validate too).
      macro::MechanicsParameters mechanics_parameters;
      mechanics_parameters.parse_parameters(prm);
      macro::FeedingParameters feeding_parameters;
      feeding_parameters.parse_parameters(prm);
      if (feeding_parameters.enabled && !mechanics_parameters.enabled)
        throw macro::InputError("Feeding/Enabled = true needs Mechanics/Enabled = true (the "
                                "feeding flow is staggered with the mechanics)");
      if (mechanics_parameters.enabled)
        check_mechanics_steps(parameters.time);
      CouplingParameters coupling_parameters;
      coupling_parameters.parse_parameters(prm);
      check_coupled_scene(coupling_parameters, mechanics_parameters, dim);
      std::unique_ptr<macro::StaggeredCasting<dim>> casting;
      std::unique_ptr<macro::MechanicsOutput<dim>> mechanics_output;
      std::unique_ptr<CoupledCasting<dim>> coupled;
      if (mechanics_parameters.enabled)
      {
        casting = std::make_unique<macro::StaggeredCasting<dim>>(
            model, mechanics_parameters, feeding_parameters);
        casting->setup();
        mechanics_output = std::make_unique<macro::MechanicsOutput<dim>>(*casting);
      }
      if (coupling_parameters.enabled())
      {
        coupled = std::make_unique<CoupledCasting<dim>>(
            *casting,
            coupling_parameters,
            dummy_settings(coupling_parameters,
                           mechanics_parameters,
                           feeding_parameters,
                           model.solidification_path()),
            feeding_parameters);
        coupled->setup();
      }
      if (command_line.validate)
      {
        if (root)
          std::cout << "hottear cast: scene '" << command_line.scene_file << "' is valid ("
                    << model.get_triangulation().n_global_active_cells() << " cells, "
                    << model.get_dof_handler().n_dofs() << " unknowns"
                    << (micro_path
                            ? ", micro path of " +
                                  std::to_string(micro_path->table->points().size()) + " rows"
                            : std::string())
                    << (coupled ? ", " + std::to_string(coupled->points().size()) +
                                      " coupled points"
                                : std::string())
                    << ").\n";
        return 0;
      }
      const CheckpointSettings checkpoint = parse_checkpoint(prm, model.macro_step());
      OutputDirectory output(prm.get("Output directory"));
      if (checkpoint.resume)
        output.keep_existing_files();
      if (root)
        describe(model);

      macro::ThermalOutput<dim> writer(
          model,
          [&](const std::string &name) { return output.file(name); },
          checkpoint.resume,
          mechanics_output.get());
      std::unique_ptr<CouplingOutput<dim>> coupling_output;
      if (coupled)
        coupling_output = std::make_unique<CouplingOutput<dim>>(
            *coupled, [&](const std::string &name) { return output.file(name); }, root);
      const std::vector<macro::CheckpointComponent> components = checkpoint_components(
          checkpoint_settings(prm), model, writer, casting.get(), coupled.get(), coupling_output.get());
      const std::string checkpoint_directory = output.path() + "/checkpoint";
      unsigned int step = 0;
      const auto report = [&](const macro::ThermalModel<dim> &m)
          {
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
          };
      model.add_observer(
          [&](const macro::ThermalModel<dim> &m)
          {
            writer.write_step(m);
            report(m);
          });
      const auto wall_start = std::chrono::steady_clock::now();
      if (checkpoint.resume)
      {
        double t = 0.;
        try
        {
          t = macro::read_checkpoint(checkpoint_directory, components, MPI_COMM_WORLD);
        }
        catch (const macro::SolverError &e)
        {
          // A checkpoint that does not fit is bad input, not a failed solve.
          throw macro::InputError(e.what());
        }
        if (root)
          std::cout << "*** Resumed from " << checkpoint_directory << " at t = " << t << " s\n";
      }
      else
      {
        model.reset_to_initial_state();
        writer.write_step(model);
        if (coupling_output)
          coupling_output->write_step(model.time());
        report(model);
      }
      const double macro_step = model.macro_step();
      if (casting)
      {
        StaggeredExtras<dim> extras;
        extras.coupled             = coupled.get();
        extras.coupling_output     = coupling_output.get();
        extras.checkpoint_interval = checkpoint.interval;
        extras.checkpoint          = [&](const double t)
        {
          macro::write_checkpoint(checkpoint_directory, t, components, MPI_COMM_WORLD);
          if (root)
            std::cout << "*** Checkpoint at t = " << t << " s\n";
        };
        run_staggered(*casting, model, writer, report, extras, root);
      }
      else
      model.run_from_current_state(
          [&](const macro::ThermalModel<dim> &m)
          {
            if (checkpoint.interval <= 0.)
              return;
            const long k = std::lround(m.time() / macro_step);
            const long per_checkpoint = std::lround(checkpoint.interval / macro_step);
            if (k % per_checkpoint == 0)
            {
              macro::write_checkpoint(checkpoint_directory, m.time(), components, MPI_COMM_WORLD);
              if (root)
                std::cout << "*** Checkpoint at t = " << m.time() << " s\n";
            }
          });
      writer.finish(model);
      if (coupling_output)
        coupling_output->write_summary(
            model.time(),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
      finish_run(prm, command_line, model, output, micro_path ? &*micro_path : nullptr,
                 coupled.get(), coupling_output.get());
      return 0;
    }
    /** Everything after the scene is read: parameters, models, the run. */
    int
    run_scene(dealii::ParameterHandler &prm, const CommandLine &command_line)
    {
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
  } // namespace

  int
  run_cast(const std::vector<std::string> &given)
  {
    // --resume DIR = --output DIR --set Checkpoint/Resume=true.
    std::vector<std::string> arguments;
    std::string resume;
    for (std::size_t k = 0; k < given.size(); ++k)
      if (given[k] == "--resume")
      {
        if (k + 1 >= given.size())
          throw SceneError("hottear cast: --resume needs a value (the output directory of the "
                           "run to continue).");
        resume = given[++k];
      }
      else
        arguments.push_back(given[k]);
    CommandLine command_line = parse_command_line("cast", arguments);
    if (!resume.empty())
    {
      if (!std::filesystem::exists(resume + "/checkpoint/checkpoint.txt"))
        throw SceneError("hottear cast --resume " + resume + ": no checkpoint in " + resume +
                         "/checkpoint (set Checkpoint/Interval > 0 in the run to continue)");
      command_line.output_directory = resume;
      command_line.overrides.emplace_back("Checkpoint/Resume", "true");
    }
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
    // Every input error names the scene file as well as the entry.
    try
    {
      return run_scene(prm, command_line);
    }
    catch (const macro::InputError &error)
    {
      throw macro::InputError("Scene '" + command_line.scene_file + "': " + error.what());
    }
  }
} // namespace hottear::coupling
