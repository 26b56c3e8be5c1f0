// Work-precision benchmark of the thermal casting model (docs/macro.md,
// "Error against run time"): error against wall time over ARKode tolerances
// and mesh levels, for the Neumann slab (front position against the closed
// form) and the casting in its mould (solidification time at the probes
// against a fine reference run). Median wall time of repeated runs.
//
//   bench_thermal [OUTPUT_DIR] [--quick]
//
// writes OUTPUT_DIR/bench_thermal.csv, work_precision_neumann.svg and
// work_precision_casting.svg, and prints the Markdown tables.
#include <deal.II/base/mpi.h>

#include <macro/thermal/thermal_model.h>
#include <macro/verification/neumann_solution.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace
{
  using namespace hottear::macro;

  struct Sample
  {
    std::string scene;
    unsigned int level;
    double rtol;
    double error;
    double wall;
    long steps, newton_failures, error_test_failures;
  };

  ThermalParameters
  neumann_scene(const unsigned int cells, const double rtol)
  {
    ThermalParameters p;
    p.geometry.type                 = "slab";
    p.geometry.length               = 0.1;
    p.geometry.width                = 0.1 / cells;
    p.geometry.cells_along_length   = cells;
    p.material.liquidus_temperature = 900.05;
    p.material.solidus_temperature  = 899.95;
    p.initial.temperature           = 950.;
    p.boundary.left_type            = "temperature";
    p.boundary.left_temperature     = 300.;
    p.time.end_time                 = 10.;
    p.time.output_interval          = 1.;
    p.time.relative_tolerance       = rtol;
    p.time.absolute_tolerance       = 100. * rtol;
    p.output.write_fields           = false;
    return p;
  }

  ThermalParameters
  casting_scene(const unsigned int cells_across, const double rtol)
  {
    ThermalParameters p;
    p.geometry.type                      = "casting";
    p.geometry.cells_across_width        = cells_across;
    p.boundary.heat_transfer_ids         = { 0 };
    p.boundary.heat_transfer_coefficient = 50.;
    p.time.end_time                      = 300.;
    p.time.output_interval               = 1.;
    p.time.relative_tolerance            = rtol;
    p.time.absolute_tolerance            = 100. * rtol;
    p.output.write_fields                = false;
    p.output.probe_points                = { { 0.05, 0.005 }, { 0.005, 0.005 }, { 0.05, 0.025 } };
    return p;
  }

  /** Runs @p p; returns the quantity of interest per output time and the statistics. */
  std::pair<std::vector<double>, SolverStatistics>
  run_neumann(const ThermalParameters &p)
  {
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    std::vector<double> fronts;
    model.add_observer([&](const ThermalModel<2> &m) { fronts.push_back(m.front_position()); });
    model.run();
    return { fronts, model.statistics() };
  }

  /** Solidus crossing time at each probe, interpolated in the probe history. */
  std::pair<std::vector<double>, SolverStatistics>
  run_casting(const ThermalParameters &p)
  {
    ThermalModel<2> model(p, MPI_COMM_SELF);
    model.setup();
    const double solidus = p.material.solidus_temperature;
    std::vector<double> crossing(p.output.probe_points.size(), -1.), previous;
    double previous_time = 0.;
    model.add_observer(
        [&](const ThermalModel<2> &m)
        {
          const auto values = m.probe_values();
          for (unsigned int i = 0; i < values.size(); ++i)
            if (crossing[i] < 0. && !previous.empty() && values[i].temperature <= solidus)
              crossing[i] = previous_time + (previous[i] - solidus) /
                                                (previous[i] - values[i].temperature) *
                                                (m.time() - previous_time);
          previous.clear();
          for (const auto &v : values)
            previous.push_back(v.temperature);
          previous_time = m.time();
        });
    model.run();
    return { crossing, model.statistics() };
  }

  double
  median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }

  template <typename Run, typename Error>
  Sample
  measure(const std::string &scene,
          const unsigned int level,
          const double rtol,
          const ThermalParameters &p,
          const Run &run,
          const Error &error,
          const unsigned int repeats)
  {
    std::vector<double> walls;
    std::pair<std::vector<double>, SolverStatistics> result;
    for (unsigned int r = 0; r < repeats; ++r)
    {
      const auto start = std::chrono::steady_clock::now();
      try
      {
        result = run(p);
      }
      catch (const std::exception &e)
      {
        std::cerr << scene << " level " << level << " rtol " << rtol << " failed: " << e.what()
                  << "\n";
        return { scene, level, rtol, NAN, NAN, 0, 0, 0 };
      }
      walls.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      // One run is enough to know that a long run stays long.
      if (walls.back() > 20.)
        break;
    }
    const auto &s = result.second;
    Sample sample{ scene,
                   level,
                   rtol,
                   error(result.first),
                   median(walls),
                   s.n_steps,
                   s.n_nonlinear_convergence_failures,
                   s.n_error_test_failures };
    std::cerr << scene << " level " << level << " rtol " << rtol << ": error " << sample.error
              << ", wall " << sample.wall << " s, steps " << sample.steps << "\n";
    return sample;
  }

  void
  write_svg(const std::vector<Sample> &samples,
            const std::string &scene,
            const std::string &ylabel,
            const std::string &file)
  {
    std::map<unsigned int, std::vector<const Sample *>> by_level;
    double x0 = 1e300, x1 = 0., y0 = 1e300, y1 = 0.;
    for (const auto &s : samples)
      if (s.scene == scene && std::isfinite(s.error) && s.error > 0.)
      {
        by_level[s.level].push_back(&s);
        x0 = std::min(x0, s.wall), x1 = std::max(x1, s.wall);
        y0 = std::min(y0, s.error), y1 = std::max(y1, s.error);
      }
    const double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1));
    const double ly0 = std::floor(std::log10(y0)), ly1 = std::ceil(std::log10(y1));
    const double W = 640, H = 440, L = 80, R = 150, T = 30, B = 60;
    const auto px = [&](double x) { return L + (std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R); };
    const auto py = [&](double y)
    { return H - B - (std::log10(y) - ly0) / (ly1 - ly0) * (H - T - B); };
    std::ofstream out(file);
    out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
        << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
           "fill='white'/>\n";
    for (double e = lx0; e <= lx1; ++e)
      out << "<line x1='" << px(std::pow(10, e)) << "' y1='" << T << "' x2='" << px(std::pow(10, e))
          << "' y2='" << H - B << "' stroke='#ddd'/><text x='" << px(std::pow(10, e)) - 12
          << "' y='" << H - B + 18 << "'>1e" << e << "</text>\n";
    for (double e = ly0; e <= ly1; ++e)
      out << "<line x1='" << L << "' y1='" << py(std::pow(10, e)) << "' x2='" << W - R << "' y2='"
          << py(std::pow(10, e)) << "' stroke='#ddd'/><text x='" << L - 40 << "' y='"
          << py(std::pow(10, e)) + 4 << "'>1e" << e << "</text>\n";
    out << "<text x='" << (W - R + L) / 2 - 40 << "' y='" << H - 15 << "'>wall time (s)</text>\n"
        << "<text x='15' y='" << (H - B + T) / 2 << "' transform='rotate(-90 15 " << (H - B + T) / 2
        << ")'>" << ylabel << "</text>\n";
    const char *colours[] = { "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b" };
    unsigned int c        = 0;
    for (const auto &[level, points] : by_level)
    {
      out << "<polyline fill='none' stroke='" << colours[c % 6] << "' stroke-width='2' points='";
      for (const auto *s : points)
        out << px(s->wall) << ',' << py(s->error) << ' ';
      out << "'/>\n";
      for (const auto *s : points)
        out << "<circle cx='" << px(s->wall) << "' cy='" << py(s->error) << "' r='3' fill='"
            << colours[c % 6] << "'><title>rtol " << s->rtol << "</title></circle>\n";
      out << "<text x='" << W - R + 10 << "' y='" << T + 20 + 18 * c << "' fill='" << colours[c % 6]
          << "'>" << (scene == "neumann" ? "cells " : "cells across ") << level << "</text>\n";
      ++c;
    }
    out << "</svg>\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::string output = ".";
  bool quick         = false;
  for (int i = 1; i < argc; ++i)
    (std::string(argv[i]) == "--quick" ? (void)(quick = true) : (void)(output = argv[i]));

  const std::vector<double> tolerances =
      quick ? std::vector<double>{ 1e-3, 1e-5 }
            : std::vector<double>{ 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8 };
  const unsigned int repeats = quick ? 1 : 3;
  std::vector<Sample> samples;

  // Neumann slab: worst relative front error over t = 2 ... 10 s.
  const ThermalParameters base = neumann_scene(100, 1e-5);
  const verification::NeumannSolution exact(2700., 1000., 100., 4e5, 900., 300., 950.);
  const auto neumann_error = [&](const std::vector<double> &fronts)
  {
    double worst = 0.;
    for (unsigned int i = 2; i < fronts.size(); ++i)
      worst =
          std::max(worst, std::abs(fronts[i] - exact.front_position(i)) / exact.front_position(i));
    return worst;
  };
  for (const unsigned int cells : quick ? std::vector<unsigned int>{ 50, 100 }
                                        : std::vector<unsigned int>{ 50, 100, 200, 400 })
    for (const double rtol : tolerances)
      samples.push_back(measure(
          "neumann", cells, rtol, neumann_scene(cells, rtol), run_neumann, neumann_error, repeats));

  // Casting: worst relative error of the probes' solidification times
  // against a finer mesh (8 cells across) at rtol 1e-7.
  const unsigned int finest = quick ? 2 : 8;
  const auto reference      = run_casting(casting_scene(finest, 1e-7)).first;
  std::cerr << "casting reference (" << finest << " cells across, rtol 1e-7): ";
  for (const double t : reference)
    std::cerr << t << " s ";
  std::cerr << "\n";
  const auto casting_error = [&](const std::vector<double> &times)
  {
    double worst = 0.;
    for (unsigned int i = 0; i < times.size(); ++i)
      worst =
          std::max(worst, times[i] < 0. ? 1. : std::abs(times[i] - reference[i]) / reference[i]);
    return worst;
  };
  for (const unsigned int across :
       quick ? std::vector<unsigned int>{ 1 } : std::vector<unsigned int>{ 2, 4 })
    for (const double rtol : tolerances)
      samples.push_back(measure("casting",
                                across,
                                rtol,
                                casting_scene(across, rtol),
                                run_casting,
                                casting_error,
                                repeats));

  std::ofstream csv(output + "/bench_thermal.csv");
  csv << "scene,level,relative_tolerance,error,wall_time_s,steps,newton_failures,error_test_"
         "failures\n";
  for (const auto &s : samples)
    csv << s.scene << ',' << s.level << ',' << s.rtol << ',' << s.error << ',' << s.wall << ','
        << s.steps << ',' << s.newton_failures << ',' << s.error_test_failures << '\n';
  for (const std::string scene : { "neumann", "casting" })
  {
    std::cout
        << "\n### " << scene << "\n\n| " << (scene == "neumann" ? "cells" : "cells across")
        << " | rtol | error | wall time (s) | steps | Newton failures | error-test failures |\n"
        << "|---|---|---|---|---|---|---|\n";
    for (const auto &s : samples)
      if (s.scene == scene)
        std::cout << "| " << s.level << " | " << s.rtol << " | " << std::setprecision(3) << s.error
                  << " | " << s.wall << " | " << s.steps << " | " << s.newton_failures << " | "
                  << s.error_test_failures << " |\n";
  }
  write_svg(samples, "neumann", "front error (relative)", output + "/work_precision_neumann.svg");
  write_svg(samples,
            "casting",
            "solidification-time error (relative)",
            output + "/work_precision_casting.svg");
  return 0;
}
