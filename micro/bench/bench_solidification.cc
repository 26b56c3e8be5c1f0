// Benchmark: the solidification of every elementary triangle of an RVE (issue 4).
//
//   bench_solidification [--grains N] [--seed S] [--dt DT] [--target G]
//                        [--cells n] [--grading Q] [--theta T] [--scheme be|bdf2]
//                        [--copies C] [--repeat R] [--no-reference] [--path]
//
// Tessellates N random grains (D_av = 100 um, box), takes one triangle per
// channel (its two mirror triangles share one solution) and one per boundary
// face, and cools them from the liquidus at -1 K/s in caller steps of DT
// seconds until the RVE solid fraction (area-weighted over all triangles)
// reaches G, with each model (scheil, lever, back-diffusion). Prints one
// Markdown row per model: wall and CPU time, sub-steps, Newton iterations,
// memory per triangle, and the error of every triangle's liquid fraction
// 1 - g against a fine back-diffusion reference (80 cells, max liquid change
// 0.01) driven through the same temperatures. --copies C repeats the
// triangles C times (timing of large batches). --path prints instead the
// solidification path of the RVE (gs against T, every 5 K, for the three
// models, and the fraction of triangles fully solid). Build in Release.

#include <micro/microstructure/nuclei.h>
#include <micro/solidification/wedge_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

namespace
{
  using namespace hottear::micro;
  using Clock = std::chrono::steady_clock;

  /** Peak resident set size of this process so far, in MiB (VmHWM). */
  double
  peak_memory_mib()
  {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("VmHWM:", 0) == 0)
        return std::stod(line.substr(6)) / 1024.;
    return -1;
  }

  /** Area-weighted solid fraction of the triangles. */
  double
  rve_solid_fraction(const WedgeSolidificationBatch &batch, const std::vector<double> &areas)
  {
    double solid = 0, total = 0;
    for (unsigned t = 0; t < batch.n_triangles(); ++t)
    {
      solid += areas[t] * batch.solid_fraction(t);
      total += areas[t];
    }
    return solid / total;
  }

  struct Run
  {
    double wall = 0, cpu = 0, final_temperature = 0, rve_fraction = 0;
    unsigned n_steps = 0, max_substeps = 0; // most sub-steps of one triangle in one advance()
    double substeps = 0, newton = 0;
    std::size_t bytes = 0;
    std::vector<double> fractions;
  };

  /**
   * Cools @p heights at -1 K/s in steps @p dt until the RVE solid fraction
   * reaches @p target, or for exactly @p n_steps steps when that is > 0.
   */
  Run
  cool(const std::vector<double> &heights,
       const std::vector<double> &areas,
       const SolidificationModel model,
       const WedgeGrid &grid,
       const double dt,
       const double target,
       const unsigned n_steps)
  {
    const AlloyParameters alloy;
    Run run;
    const auto wall0   = Clock::now();
    const auto cpu0    = std::clock();
    auto batch         = WedgeSolidificationBatch(heights, alloy, model, grid);
    double temperature = liquidus_temperature(alloy);
    for (unsigned step = 1;; ++step)
    {
      temperature -= dt;
      batch.advance(temperature, dt);
      run.substeps += batch.n_substeps();
      run.newton += batch.n_newton_iterations();
      run.max_substeps = std::max(run.max_substeps, batch.max_substeps());
      run.n_steps      = step;
      if (n_steps ? step == n_steps
                  : rve_solid_fraction(batch, areas) >= target || batch.eutectic_reached())
        break;
    }
    run.wall              = std::chrono::duration<double>(Clock::now() - wall0).count();
    run.cpu               = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    run.final_temperature = temperature;
    run.rve_fraction      = rve_solid_fraction(batch, areas);
    run.bytes             = batch.bytes_per_triangle();
    run.fractions         = batch.solid_fractions();
    run.newton            = run.substeps > 0 ? run.newton / run.substeps : 0;
    run.substeps /= heights.size();
    return run;
  }

  /** gs against T every 5 K for the three models, cooling at -1 K/s in 1 s steps. */
  void
  print_path(const std::vector<double> &heights,
             const std::vector<double> &areas,
             const WedgeGrid &grid)
  {
    const AlloyParameters alloy;
    std::vector<WedgeSolidificationBatch> batches;
    for (const auto model : { SolidificationModel::scheil,
                              SolidificationModel::lever,
                              SolidificationModel::back_diffusion })
      batches.emplace_back(heights, alloy, model, grid);
    std::printf("| T (K) | gs Scheil | gs lever | gs back-diffusion | triangles fully solid |\n"
                "|---|---|---|---|---|\n");
    double temperature = liquidus_temperature(alloy);
    for (unsigned step = 1; temperature > alloy.eutectic_temperature - 1; ++step)
    {
      temperature -= 1;
      for (auto &b : batches)
        b.advance(temperature, 1);
      if (step % 5 == 0 || batches[2].eutectic_reached())
      {
        unsigned n_solid = 0;
        for (unsigned t = 0; t < heights.size(); ++t)
          n_solid += batches[2].fully_solid(t);
        std::printf("| %.1f | %.4f | %.4f | %.4f | %.3f |\n",
                    temperature,
                    rve_solid_fraction(batches[0], areas),
                    rve_solid_fraction(batches[1], areas),
                    rve_solid_fraction(batches[2], areas),
                    double(n_solid) / heights.size());
      }
      if (batches[2].eutectic_reached())
        break;
    }
  }

  const char *
  name(const SolidificationModel model)
  {
    switch (model)
    {
    case SolidificationModel::scheil:
      return "scheil";
    case SolidificationModel::lever:
      return "lever";
    default:
      return "back-diffusion";
    }
  }
} // namespace

int
main(int argc, char **argv)
{
  RandomNucleiParameters nuclei_parameters;
  double dt = 1, target = 0.98;
  unsigned copies = 1, repeat = 3;
  bool reference = true, path = false;
  WedgeGrid grid;
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    auto next           = [&]() { return k + 1 < argc ? std::string(argv[++k]) : std::string(); };
    if (a == "--grains")
      nuclei_parameters.n_grains = std::stoul(next());
    else if (a == "--seed")
      nuclei_parameters.seed = std::stoull(next());
    else if (a == "--dt")
      dt = std::stod(next());
    else if (a == "--target")
      target = std::stod(next());
    else if (a == "--cells")
      grid.n_cells = std::stoul(next());
    else if (a == "--grading")
      grid.grading = std::stod(next());
    else if (a == "--theta")
      grid.max_liquid_change = std::stod(next());
    else if (a == "--scheme")
      grid.time_scheme = next() == "be" ? DiffusionScheme::backward_euler : DiffusionScheme::bdf2;
    else if (a == "--copies")
      copies = std::stoul(next());
    else if (a == "--repeat")
      repeat = std::stoul(next());
    else if (a == "--no-reference")
      reference = false;
    else if (a == "--path")
      path = true;
    else
    {
      std::fprintf(stderr, "bench_solidification: unknown argument %s\n", a.c_str());
      return 1;
    }
  }

  const Topology topology =
      tessellate(generate_random_nuclei(nuclei_parameters), BoundaryKind::box);
  std::vector<double> heights, areas;
  for (unsigned c = 0; c < copies; ++c)
  {
    for (const auto &channel : topology.channels)
    {
      heights.push_back(channel.height);
      areas.push_back(channel.height * channel.length); // both mirror triangles
    }
    for (const auto &face : topology.boundary_faces)
    {
      heights.push_back(face.height);
      areas.push_back(0.5 * face.height * face.length);
    }
  }
  auto sorted = heights;
  std::sort(sorted.begin(), sorted.end());
  std::printf("RVE: %u grains, seed %llu: %u channels + %u boundary faces = %zu triangles "
              "(x %u); H: min %.1f, median %.1f, max %.1f um\n",
              topology.n_grains(),
              static_cast<unsigned long long>(nuclei_parameters.seed),
              topology.n_channels(),
              topology.n_boundary_faces(),
              heights.size() / copies,
              copies,
              1e6 * sorted.front(),
              1e6 * sorted[sorted.size() / 2],
              1e6 * sorted.back());
  std::printf("grid: %u cells, grading %g, %s, max liquid change %g; caller dt %g s, target gs "
              "%g\n\n",
              grid.n_cells,
              grid.grading,
              grid.time_scheme == DiffusionScheme::bdf2 ? "BDF2" : "backward Euler",
              grid.max_liquid_change,
              dt,
              target);
  if (path)
  {
    print_path(heights, areas, grid);
    return 0;
  }
  std::printf("| model | triangles | T at gs (K) | gs | sub-steps / triangle | most sub-steps "
              "in one step | Newton / sub-step | wall (s) | CPU (s) | bytes / triangle | max "
              "error of g | max rel. error of 1 - g (1 - g >= 0.01) | rel. error of 1 - gs |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto model : { SolidificationModel::scheil,
                            SolidificationModel::lever,
                            SolidificationModel::back_diffusion })
  {
    std::vector<Run> runs;
    for (unsigned r = 0; r < repeat; ++r)
      runs.push_back(cool(heights, areas, model, grid, dt, target, 0));
    std::sort(runs.begin(), runs.end(), [](const Run &a, const Run &b) { return a.wall < b.wall; });
    const Run &run     = runs[runs.size() / 2];
    std::string errors = "| - | - | - |";
    if (model == SolidificationModel::back_diffusion && reference)
    {
      WedgeGrid fine         = grid;
      fine.n_cells           = 80;
      fine.max_liquid_change = 0.01;
      fine.time_scheme       = DiffusionScheme::bdf2;
      const Run ref          = cool(heights, areas, model, fine, dt, target, run.n_steps);
      double worst_absolute = 0, worst_relative = 0;
      for (std::size_t t = 0; t < heights.size(); ++t)
      {
        const double e = std::abs(run.fractions[t] - ref.fractions[t]);
        worst_absolute = std::max(worst_absolute, e);
        if (1 - ref.fractions[t] >= 0.01)
          worst_relative = std::max(worst_relative, e / (1 - ref.fractions[t]));
      }
      char buffer[96];
      std::snprintf(buffer,
                    sizeof buffer,
                    "| %.1e | %.1e | %.1e |",
                    worst_absolute,
                    worst_relative,
                    std::abs(run.rve_fraction - ref.rve_fraction) / (1 - ref.rve_fraction));
      errors = buffer;
    }
    std::printf("| %s | %zu | %.1f | %.4f | %.1f | %u | %.2f | %.4f | %.4f | %zu %s\n",
                name(model),
                heights.size(),
                run.final_temperature,
                run.rve_fraction,
                run.substeps,
                run.max_substeps,
                run.newton,
                run.wall,
                run.cpu,
                run.bytes,
                errors.c_str());
    std::fflush(stdout);
  }
  std::printf("\npeak RSS %.0f MiB\n", peak_memory_mib());
  return 0;
}
