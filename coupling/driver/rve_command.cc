// `hottear rve` and `hottear demo`: one standalone RVE.

#include <deal.II/base/parameter_handler.h>

#include <micro/base/format.h>
#include <micro/mechanics/load_cases.h>
#include <micro/output/atomic_file.h>
#include <micro/output/curve_plot.h>
#include <micro/output/network_tables.h>
#include <micro/output/rve_pictures.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <coupling/driver/commands.h>
#include <coupling/rve/macro_run.h>
#include <coupling/rve/rve_plots.h>
#include <coupling/rve/rve_scene.h>
#include <coupling/rve/sweep.h>
#include <coupling/rve/tension_steps.h>
#include <coupling/scene/json_text.h>
#include <coupling/scene/output_directory.h>
#include <coupling/scene/scene_io.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace hottear::coupling
{
  namespace
  {
    /**
     * The embedded default of `hottear demo`: the source paper's 200-grain RVE at gs = 0.92, with
     * pictures of the first, middle and last of its 92 steps.
     */
    const char *const demo_scene =
        R"(# hottear demo: 200-grain RVE, D_av = 100 um, uniform gs = 0.92, pulled to 4 % at 4e-3 1/s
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
subsection Load
  set Case        = tension
  set Strain rate = 4e-3
  set Final strain = 0.04
  set Feeding     = ideal
end
subsection Output
  set Save every = 46
end
)";

    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /** Extra "key": value lines of summary.json (values already JSON). */
    using JsonFields = std::vector<std::pair<std::string, std::string>>;

    void
    write_summary(const micro::Topology &topology,
                  const micro::SolidState &state,
                  const RveScene &scene,
                  const double tessellation_s,
                  const JsonFields &extra,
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
          << "  \"load_case\": " << json_string(scene.load_case) << ",\n";
      for (const auto &[key, value] : extra)
        out << "  " << json_string(key) << ": " << value << ",\n";
      out << "  \"tessellation_time_s\": " << tessellation_s << "\n"
          << "}\n";
      file.commit();
    }

    const char *
    backend_name(const micro::SolverStatistics &s)
    {
      return s.backend.empty() ? "none" : s.backend.c_str();
    }

    /**
     * One tension test with the feeding of @p t: historySUFFIX.csv,
     * closuresSUFFIX.csv, the saved steps, and the summary fields (keys
     * ending in @p suffix). Its records go to @p curve for the plots.
     */
    JsonFields
    run_tension(const RveScene &scene,
                const micro::TensionParameters &t,
                const std::string &suffix,
                const micro::Topology &topology,
                const micro::SolidState &state,
                const std::vector<char> &bridged,
                micro::RveSolidification *solidifying,
                OutputDirectory &output,
                TensionCurve &curve)
    {
      std::cout << "*** Tension: strain rate " << t.strain_rate << " 1/s to strain " << t.final_strain
                << ", feeding " << (t.ideal_feeding ? "ideal" : "none") << ", P_0 = " << t.pressure << " Pa\n";
      micro::NetworkState initial = micro::reference_state(topology);
      if (!bridged.empty())
        initial.bridged = bridged;
      const unsigned every = scene.progress_interval;
      const auto progress  = [&](const micro::TensionRecord &r) {
        if (every > 0 && r.n_steps > 0 && r.n_steps % every == 0)
          std::cout << "    step " << r.n_steps << "  strain " << r.strain << "  stress_xx " << r.stress_xx
                    << " Pa  clusters " << r.n_clusters << "  bridges " << r.n_bridges << "\n";
      };
      micro::TensionParameters tension = t;
      std::optional<TensionStepWriter> step_writer;
      if (scene.save_every > 0)
      {
        step_writer.emplace(scene, topology, output, t.ideal_feeding, suffix);
        tension.observer = [&](const micro::TensionStep &step) { step_writer->observe(step); };
      }
      const micro::TensionResult result = micro::run_tension_test(topology,
                                                                  state,
                                                                  scene.mechanics,
                                                                  tension,
                                                                  scene.steps,
                                                                  initial,
                                                                  progress,
                                                                  solidifying,
                                                                  scene.cooling.cooling_rate);
      if (step_writer)
        step_writer->finish();

      micro::AtomicFile history(output.file("history" + suffix + ".csv"));
      auto &out = history.stream();
      out.precision(10);
      out << "time_s,strain,stress_xx_Pa,stress_yy_Pa,stress_xy_Pa,n_clusters,n_steps,n_bridges,"
             "effective_stress_xx_Pa,effective_stress_yy_Pa,effective_stress_xy_Pa,p_min_Pa,max_pressure_Pa,"
             "pc_max_Pa,n_cavitating,n_pores,pore_area_m2,dissipation_W_per_m,liquid_area_m2,"
             "feeding_rate_m2_per_s,backward_error,mass_imbalance,force_imbalance,solid_fraction,n_held,"
             "n_slid_faces"
          << (solidifying ? ",temperature_K" : "") << "\n";
      for (const micro::TensionRecord &r : result.history)
      {
        out << r.time << ',' << r.strain << ',' << r.stress_xx << ',' << r.stress_yy << ',' << r.stress_xy << ','
            << r.n_clusters << ',' << r.n_steps << ',' << r.n_bridges << ',' << r.effective_stress_xx << ','
            << r.effective_stress_yy << ',' << r.effective_stress_xy << ','
            << r.min_pressure << ',' << r.max_pressure << ',' << r.widest_cavitation_pressure << ','
            << r.n_cavitating << ',' << r.n_pores << ',' << r.pore_area << ',' << r.dissipation << ','
            << r.liquid_area << ',' << r.feeding_rate << ','
            << r.backward_error << ',' << r.mass_imbalance << ',' << r.force_imbalance << ',' << r.solid_fraction
            << ',' << r.n_held << ',' << r.n_slid_faces;
        if (solidifying)
          out << ',' << r.temperature;
        out << '\n';
      }
      history.commit();
      {
        micro::AtomicFile closures(output.file("closures" + suffix + ".csv"));
        closures.stream().precision(10);
        closures.stream() << "channel,grain_a,grain_b,strain\n";
        for (const auto &[c, strain] : result.closures)
          closures.stream() << c << ',' << topology.channels[c].grains[0] << ',' << topology.channels[c].grains[1]
                            << ',' << strain << '\n';
        closures.commit();
      }
      if (t.cavitation)
      {
        micro::AtomicFile pores(output.file("pores" + suffix + ".csv"));
        pores.stream().precision(10);
        pores.stream() << "channel,grain_a,grain_b,strain,pore_pressure_Pa\n";
        for (const auto &[c, strain] : result.pores)
          pores.stream() << c << ',' << topology.channels[c].grains[0] << ',' << topology.channels[c].grains[1]
                         << ',' << strain << ',' << result.final_state.pore_pressure[c] << '\n';
        pores.commit();
      }
      double p_min = std::numeric_limits<double>::infinity(), pc_max = -std::numeric_limits<double>::infinity();
      for (const micro::TensionRecord &r : result.history)
      {
        p_min  = std::min(p_min, r.min_pressure);
        pc_max = std::max(pc_max, r.widest_cavitation_pressure);
      }

      curve.history             = result.history;
      curve.ideal_feeding       = t.ideal_feeding;
      const double final_strain = result.history.empty() ? 0 : result.history.back().strain;
      const double final_stress = result.history.empty() ? 0 : result.history.back().stress_xx;
      if (result.ended_early)
        std::cout << "    the load path ended early (" << micro::status_name(result.status) << ") at strain "
                  << final_strain << ": " << result.end_reason << "\n";
      std::cout << "    " << result.n_steps << " steps (" << result.n_rejected << " rejected, " << result.n_located
                << " shortened to closures or nucleations), " << result.n_solves << " solves, final strain " << final_strain
                << ", stress_xx " << final_stress << " Pa, " << result.closures.size() << " bridges formed, "
                << result.held.size() << " repulsive films held at d/2";
      if (t.cavitation)
        std::cout << ", " << result.pores.size() << " pores"
                  << (result.pores.empty() ? std::string()
                                           : " (first at strain " + json_number(result.pores.front().second) + ")");
      std::cout << "\n";
      if (step_writer)
      {
        std::cout << "    saved " << step_writer->n_saved() << " steps to " << output.path() << "/"
                  << step_writer->folder() << " (";
        const char *separator = "";
        for (const auto &[format, on] : { std::pair<const char *, bool>{ "svg", scene.step_svg },
                                          { "png", scene.step_png },
                                          { "vtu + .pvd", scene.step_vtu } })
          if (on)
          {
            std::cout << separator << format;
            separator = ", ";
          }
        std::cout << ")\n";
      }
      std::cout << "    solver " << backend_name(result.solver) << ": analysis " << result.solver.analysis_seconds
                << " s, factorization " << result.solver.factorization_seconds << " s, solve "
                << result.solver.solve_seconds << " s, assembly " << result.assembly_seconds
                << " s; largest backward error " << result.solver.max_backward_error << "\n";
      const micro::TensionRecord *last = result.history.empty() ? nullptr : &result.history.back();
      JsonFields fields = {
        { "n_steps", std::to_string(result.n_steps) },
        { "n_rejected_steps", std::to_string(result.n_rejected) },
        { "n_solves", std::to_string(result.n_solves) },
        { "final_strain", json_number(final_strain) },
        { "final_stress_xx_Pa", json_number(final_stress) },
        { "final_stress_yy_Pa", json_number(last ? last->stress_yy : 0.) },
        { "final_effective_stress_xx_Pa", json_number(last ? last->effective_stress_xx : 0.) },
        { "final_effective_stress_yy_Pa", json_number(last ? last->effective_stress_yy : 0.) },
        { "n_bridges_formed", std::to_string(result.closures.size()) },
        { "p_min_Pa", json_number(result.history.empty() ? 0. : p_min) },
        { "pc_max_Pa", json_number(result.history.empty() ? 0. : pc_max) },
        { "n_pores", std::to_string(result.pores.size()) },
        { "pore_area_m2", json_number(result.history.empty() ? 0. : result.history.back().pore_area) },
        { "n_clusters",
          std::to_string(result.history.empty() ? topology.n_grains()
                                                : result.history.back().n_clusters) },
        { "ended_early", result.ended_early ? "true" : "false" },
        { "end_status", json_string(micro::status_name(result.status)) },
        { "end_reason", json_string(result.end_reason) },
        { "torn_strain", json_number(result.torn_strain) },
        { "n_films_held", std::to_string(result.held.size()) },
        { "n_located_steps", std::to_string(result.n_located) },
        { "max_film_loss", json_number(result.max_film_loss) },
        { "max_closure_error", json_number(result.max_closure_error) },
        { "solver_backend", json_string(backend_name(result.solver)) },
        { "max_backward_error", json_number(result.solver.max_backward_error) },
        { "analysis_time_s", json_number(result.solver.analysis_seconds) },
        { "factorization_time_s", json_number(result.solver.factorization_seconds) },
        { "solve_time_s", json_number(result.solver.solve_seconds) },
        { "assembly_time_s", json_number(result.assembly_seconds) },
        { "n_saved_steps", std::to_string(step_writer ? step_writer->n_saved() : 0) },
        { "mechanics_time_s", json_number(result.wall_seconds) }
      };
      if (!result.pores.empty())
        fields.emplace_back("strain_first_pore", json_number(result.pores.front().second));
      for (auto &field : fields)
        field.first += suffix;
      return fields;
    }

    /** The permeability: permeability.csv, and the summary fields. */
    JsonFields
    run_permeability(const RveScene &scene,
                     const micro::Topology &topology,
                     const micro::SolidState &state,
                     const std::vector<char> &bridged,
                     OutputDirectory &output)
    {
      const auto start = Clock::now();
      const auto &d    = scene.permeability_directions;
      const micro::PermeabilityResult r =
        micro::compute_permeability(topology, state, scene.mechanics, scene.permeability_pressure_drop, d, bridged);
      const double seconds = seconds_since(start);
      micro::AtomicFile file(output.file("permeability.csv"));
      auto &out = file.stream();
      out.precision(10);
      std::vector<std::pair<std::string, double>> columns;
      if (d[0])
        columns.insert(columns.end(), { { "K_xx_m2", r.K(0, 0) }, { "K_yx_m2", r.K(1, 0) } });
      if (d[1])
        columns.insert(columns.end(), { { "K_xy_m2", r.K(0, 1) }, { "K_yy_m2", r.K(1, 1) } });
      if (d[0] && d[1])
        columns = { { "K_xx_m2", r.K(0, 0) }, { "K_xy_m2", r.K(0, 1) }, { "K_yx_m2", r.K(1, 0) }, { "K_yy_m2", r.K(1, 1) } };
      for (std::size_t k = 0; k < columns.size(); ++k)
        out << (k ? "," : "") << columns[k].first;
      out << '\n';
      for (std::size_t k = 0; k < columns.size(); ++k)
        out << (k ? "," : "") << columns[k].second;
      out << '\n';
      file.commit();
      std::cout << "*** Permeability (grains fixed, pressure drop " << scene.permeability_pressure_drop << " Pa):";
      for (const auto &[name, value] : columns)
        std::cout << " " << name << " = " << value;
      std::cout << "\n    largest mass imbalance " << r.mass_imbalance << ", backward error " << r.backward_error
                << ", sealed liquid pockets " << r.n_sealed_pockets << "\n";
      JsonFields fields;
      for (const auto &[name, value] : columns)
        fields.emplace_back(name, json_number(value));
      if (topology.boundary == micro::BoundaryKind::box)
      {
        if (d[0])
          fields.emplace_back("K_xx_from_boundary_flux_m2", json_number(r.K_from_boundary_flux[0]));
        if (d[1])
          fields.emplace_back("K_yy_from_boundary_flux_m2", json_number(r.K_from_boundary_flux[1]));
      }
      fields.emplace_back("max_backward_error", json_number(r.backward_error));
      fields.emplace_back("n_sealed_pockets", std::to_string(r.n_sealed_pockets));
      fields.emplace_back("mechanics_time_s", json_number(seconds));
      return fields;
    }

    /** Cools the RVE to the target solid fraction: solidification.csv and the summary fields. */
    JsonFields
    run_cooling(const RveScene &scene,
                const micro::Topology &topology,
                micro::SolidState &state,
                std::vector<char> &bridged,
                std::optional<micro::RveSolidification> &kept,
                OutputDirectory &output)
    {
      micro::RveSolidification &rve = kept.emplace(topology, scene.solidification);
      std::cout << "*** Solidification: " << scene.model << ", from the liquidus " << rve.temperature()
                << " K at " << scene.cooling.cooling_rate << " K/s to solid fraction " << scene.solid_fraction << "\n";
      const auto on_record = [&](micro::SolidificationRecord &r) {
        if (!scene.record_permeability)
          return;
        const micro::PermeabilityResult K =
          micro::compute_permeability(topology, rve.solid_state(), scene.mechanics, 1.0, { { true, true } }, rve.bridged());
        r.K_xx = K.K(0, 0);
        r.K_yy = K.K(1, 1);
      };
      const micro::CoolingResult result = micro::cool_to_solid_fraction(rve, scene.cooling, on_record);
      state   = rve.solid_state();
      bridged = rve.bridged();

      micro::AtomicFile file(output.file("solidification.csv"));
      auto &out = file.stream();
      out.precision(10);
      out << "time_s,temperature_K,solid_fraction,n_bridges,n_clusters,largest_cluster_fraction,"
             "isolated_channel_fraction"
          << (scene.record_permeability ? ",K_xx_m2,K_yy_m2" : "") << '\n';
      for (const micro::SolidificationRecord &r : result.history)
      {
        out << r.time << ',' << r.temperature << ',' << r.solid_fraction << ',' << r.n_bridges << ','
            << r.percolation.n_clusters << ',' << r.percolation.largest_cluster_fraction << ','
            << r.percolation.isolated_channel_fraction;
        if (scene.record_permeability)
          out << ',' << r.K_xx << ',' << r.K_yy;
        out << '\n';
      }
      file.commit();
      if (scene.pictures)
        write_solidification_plots(
            result.history, scene.record_permeability, topology.n_grains(), output);
      const micro::SolidificationRecord &last = result.history.back();
      if (!result.reached)
        std::cout << "    the eutectic was reached at solid fraction " << last.solid_fraction
                  << " before the target\n";
      std::cout << "    " << result.history.size() - 1 << " steps to " << last.temperature << " K (" << last.time
                << " s): solid fraction " << last.solid_fraction << ", " << last.n_bridges << " bridges, "
                << last.percolation.n_clusters << " clusters, isolated liquid channels "
                << 100 * last.percolation.isolated_channel_fraction << " %, " << result.wall_seconds << " s\n";
      JsonFields fields;
      if (scene.solidification.corners.enabled)
      {
        // Corner rounding: r_c of the last temperature and the solid it removed.
        micro::SolidState sharp = state;
        sharp.corner_radius.clear();
        const double r_c = state.corner_radius.empty() ? 0. : state.corner_radius.front();
        const double removed =
            micro::solid_fraction(topology, sharp) - micro::solid_fraction(topology, state);
        std::cout << "    corners rounded: r_c = " << r_c << " m, removed solid fraction "
                  << removed << "\n";
        fields = { { "corner_radius_m", json_number(r_c) },
                   { "corner_removed_solid_fraction", json_number(removed) } };
      }
      JsonFields cooling = {
        { "final_temperature_K", json_number(last.temperature) },
        { "cooling_time_s", json_number(last.time) },
        { "target_reached", result.reached ? "true" : "false" },
        { "n_bridges_from_coalescence", std::to_string(last.n_bridges) },
        { "n_clusters_after_cooling", std::to_string(last.percolation.n_clusters) },
        { "largest_cluster_fraction", json_number(last.percolation.largest_cluster_fraction) },
        { "isolated_channel_fraction", json_number(last.percolation.isolated_channel_fraction) },
        { "gs_1pct_isolated",
          json_number(result.gs_1pct_isolated) },
        { "solidification_time_s", json_number(result.wall_seconds) }
      };
      cooling.insert(cooling.end(), fields.begin(), fields.end());
      return cooling;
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
      if (!scene.macro.initial_state.empty() && !command_line.scene_file.empty() &&
          std::filesystem::path(scene.macro.initial_state).is_relative())
        scene.macro.initial_state =
            (std::filesystem::path(command_line.scene_file).parent_path() / scene.macro.initial_state)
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
        if (scene.model == "uniform")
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

      micro::SolidState state;
      std::vector<char> bridged;
      std::optional<micro::RveSolidification> cooled;
      JsonFields extra;
      if (scene.model == "uniform")
        state = micro::uniform_solid_state(topology, scene.solid_fraction);
      else
        extra = run_cooling(scene, topology, state, bridged, cooled, output);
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
        if (scene.model != "uniform")
          options.bridged = bridged;
        const std::string svg = output.file("rve.svg");
        micro::write_svg(topology, state, svg, options);
        const std::string png = output.file("rve.png");
        try_png(svg, png);
        micro::write_vtu(topology, state, output.file("rve.vtu"));
      }
      JsonFields load;
      if (scene.load_case == "tension")
      {
        // Load/Feeding = both: ideal feeding, then the same RVE (and, when it
        // keeps solidifying, the same cooled state) without feeding.
        micro::RveSolidification *solidifying =
            scene.solidify_during_load && cooled ? &*cooled : nullptr;
        std::optional<micro::RveSolidification> second;
        if (scene.feeding_both && solidifying)
          second = *solidifying;
        std::vector<TensionCurve> curves(1);
        load = run_tension(
            scene, scene.tension, "", topology, state, bridged, solidifying, output, curves[0]);
        if (scene.feeding_both)
        {
          micro::TensionParameters none = scene.tension;
          none.ideal_feeding            = false;
          curves.emplace_back();
          const JsonFields more = run_tension(scene,
                                              none,
                                              "_no_feeding",
                                              topology,
                                              state,
                                              bridged,
                                              second ? &*second : nullptr,
                                              output,
                                              curves.back());
          load.insert(load.end(), more.begin(), more.end());
        }
        if (scene.pictures)
          write_tension_plots(curves, output);
      }
      else if (scene.load_case == "permeability")
        load = run_permeability(scene, topology, state, bridged, output);
      else if (scene.load_case == "macro")
        load = run_macro(scene, output);
      extra.insert(extra.end(), load.begin(), load.end());
      write_summary(topology, state, scene, tessellation_s, extra, output.file("summary.json"));
      {
        micro::AtomicFile used(output.file("parameters_used.prm"));
        used.stream() << "# Parameters used by hottear " << command_line.command << " (scene "
                      << origin << ")\n"
                      << parameters_as_prm(prm);
        used.commit();
      }
      output.commit();

      std::cout << "*** Output in " << output.path() << ":";
      // Files in folders (the saved steps) are counted, not listed.
      std::vector<std::pair<std::string, unsigned>> folders;
      for (const auto &f : output.files())
        if (std::ifstream(output.path() + "/" + f).good())
        {
          const std::size_t slash = f.find('/');
          if (slash == std::string::npos)
            std::cout << " " << f;
          else if (!folders.empty() && folders.back().first == f.substr(0, slash + 1))
            ++folders.back().second;
          else
            folders.emplace_back(f.substr(0, slash + 1), 1);
        }
      for (const auto &[folder, n] : folders)
        std::cout << " " << folder << " (" << n << " files)";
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
    // Sweep lists: the cartesian product of cases, each a run_scene of its own.
    if (sweep_requested(prm))
      return run_sweep(prm, command_line, run_scene);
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
