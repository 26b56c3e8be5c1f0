// Benchmark: mechanics of the granular RVE (spec granular-model.md sections 4-5).
//
//   bench_mechanics [all] [--repeat R] [--csv DIR]   every part below, each in its own process
//   bench_mechanics reference    200-grain tension test end to end (tessellation + run)
//   bench_mechanics steps        work-precision of the step controls (both feeding cases)
//   bench_mechanics constraints  elimination against penalty on one solve (200 and 20,000 grains)
//   bench_mechanics scaling [--sizes N...] [--no-million]
//                                time per step with KLU and MUMPS, then 10^6 grains
//   bench_mechanics million [--backend B]   one step of 10^6 grains
//   bench_mechanics step N BACKEND SYMMETRY R   one configuration of `scaling`
//
// All RVEs: random hard-core nuclei (RandomNucleiParameters defaults: D_av =
// 100 um, separation 0.3 D_av, seed 1), box, uniform g = 0.92; the tension
// test of spec section 4 at eps_dot = 4e-3 1/s, P_0 = 0. Wall times are
// medians over R runs inside one process (R = 5 by default; a run longer
// than 20 s is not repeated). Tables are Markdown rows for
// docs/benchmarks.md, each preceded by the load average; --csv writes the
// raw data (DIR/mechanics_*.csv) the plots are drawn from. `scaling` runs
// every configuration in a child process of its own, so that each peak RSS
// (getrusage ru_maxrss) is that configuration's. Build in Release.

#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace hottear::micro;
  using Clock = std::chrono::steady_clock;

  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  double
  median(std::vector<double> v)
  {
    if (v.empty())
      return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }

  /** Peak resident set size of this process so far (getrusage), MiB. */
  double
  peak_rss_mib()
  {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.;
  }

  void
  print_load_average()
  {
    std::ifstream in("/proc/loadavg");
    std::string line;
    std::getline(in, line);
    std::cout << "\n`cat /proc/loadavg`: " << line << "\n\n";
  }

  struct Options
  {
    std::string mode = "all";
    unsigned repeat  = 5;
    std::string csv_directory;
    std::vector<unsigned> sizes = { 2000, 20000, 200000 };
    /** Closure fraction of the Heun reference of `steps` (checked against twice it). */
    double reference_fraction     = 0.01;
    bool million                  = true;
    SolverBackend million_backend = SolverBackend::automatic;
    std::vector<std::string> positional;
  };

  /** An open CSV file in the --csv directory, or a disabled one. */
  std::ofstream
  open_csv(const Options &options, const std::string &name, const std::string &header)
  {
    std::ofstream out;
    if (options.csv_directory.empty())
      return out;
    std::filesystem::create_directories(options.csv_directory);
    out.open(options.csv_directory + "/" + name);
    out.precision(10);
    out << header << "\n";
    return out;
  }

  /** A benchmark RVE; the network systems made from it keep a reference to its topology. */
  struct Rve
  {
    Topology topology;
    SolidState solid;
  };

  Rve
  make_rve(const unsigned n_grains, const double g = 0.92)
  {
    RandomNucleiParameters p;
    p.n_grains = n_grains;
    Rve rve;
    rve.topology = tessellate(generate_random_nuclei(p), BoundaryKind::box);
    rve.solid    = uniform_solid_state(rve.topology, g);
    return rve;
  }

  TensionParameters
  tension(const bool ideal_feeding)
  {
    TensionParameters t;
    t.ideal_feeding = ideal_feeding;
    return t;
  }

  const char *
  feeding_name(const bool ideal_feeding)
  {
    return ideal_feeding ? "ideal" : "none";
  }

  /** Strain at which the load path ended: the locking strain of a locked RVE. */
  double
  end_strain(const TensionResult &r)
  {
    const std::string key = "at strain ";
    const std::size_t at  = r.end_reason.rfind(key);
    if (r.ended_early && at != std::string::npos)
      return std::stod(r.end_reason.substr(at + key.size()));
    return r.history.empty() ? 0 : r.history.back().strain;
  }

  /** Why the load path ended, in a word. */
  std::string
  end_kind(const TensionResult &r)
  {
    if (!r.ended_early)
      return "final strain";
    if (r.end_reason.find("locked") != std::string::npos)
      return "locked";
    if (r.end_reason.find("slid past") != std::string::npos)
      return "neighbours changed";
    return "other: " + r.end_reason;
  }

  /** Linear interpolation of the run's sigma_xx at @p strain (constant beyond its ends). */
  double
  interpolate(const std::vector<TensionRecord> &run,
              const std::size_t first,
              const std::size_t last,
              const double strain)
  {
    if (first == last)
      return run[first].stress_xx;
    // The segment holding the strain, or the first/last one to extrapolate from.
    std::size_t j = first;
    while (j + 1 < last && run[j + 1].strain < strain)
      ++j;
    const TensionRecord &a = run[j], &b = run[j + 1];
    if (!(b.strain > a.strain))
      return b.stress_xx;
    return a.stress_xx + (strain - a.strain) * (b.stress_xx - a.stress_xx) / (b.strain - a.strain);
  }

  /** The part of two curves compared: up to @p limit and the last strain both recorded. */
  double
  compared_strain(const std::vector<TensionRecord> &run,
                  const std::vector<TensionRecord> &reference,
                  const double limit)
  {
    return std::min({ run.back().strain, reference.back().strain, limit }) * (1 + 1e-12);
  }

  /**
   * The error of spec section 5 as asked: max over the reference's strain
   * points (compared part) of |sigma_xx(eps) - sigma_ref(eps)|, the run's
   * curve linearly interpolated, relative to max |sigma_ref| there. The
   * curves jump where a bridge forms, so a closure found a strain increment
   * of 1e-7 off already costs the whole jump.
   */
  double
  max_error(const std::vector<TensionRecord> &run,
            const std::vector<TensionRecord> &reference,
            const double limit = INFINITY)
  {
    const double last = compared_strain(run, reference, limit);
    double largest = 0, error = 0;
    std::size_t k = 0;
    for (const TensionRecord &r : reference)
    {
      if (r.strain > last)
        break;
      while (k + 2 < run.size() && run[k + 1].strain < r.strain)
        ++k;
      largest               = std::max(largest, std::abs(r.stress_xx));
      const std::size_t end = std::min(k + 1, run.size() - 1);
      const double value    = r.strain <= run[k].strain
                                  ? run[k].stress_xx
                                  : interpolate(run, k, end, std::min(r.strain, run[end].strain));
      error                 = std::max(error, std::abs(value - r.stress_xx));
    }
    return error / largest;
  }

  /**
   * The same, with each reference point compared to the run's curve with the
   * same number of bridges (its branch, extrapolated linearly past the run's
   * own closure strains): the error of the stress itself, without the
   * closure timing, which closure_strain_error reports.
   */
  double
  branch_error(const std::vector<TensionRecord> &run,
               const std::vector<TensionRecord> &reference,
               const double limit = INFINITY)
  {
    const double last = compared_strain(run, reference, limit);
    std::map<unsigned, std::pair<std::size_t, std::size_t>> branch;
    for (std::size_t i = 0; i < run.size(); ++i)
    {
      const auto it = branch.find(run[i].n_bridges);
      if (it == branch.end())
        branch[run[i].n_bridges] = { i, i };
      else
        it->second.second = i;
    }
    double largest = 0, error = 0;
    for (const TensionRecord &r : reference)
    {
      if (r.strain > last)
        break;
      largest            = std::max(largest, std::abs(r.stress_xx));
      const auto it      = branch.find(r.n_bridges);
      const double value = it == branch.end()
                               ? interpolate(run, 0, run.size() - 1, r.strain)
                               : interpolate(run, it->second.first, it->second.second, r.strain);
      error              = std::max(error, std::abs(value - r.stress_xx));
    }
    return error / largest;
  }

  /** Closure timing against the reference, over the strains both runs reached. */
  struct ClosureComparison
  {
    /** Largest |eps_c - eps_c,ref| over channels bridged in both. */
    double strain_error = 0;
    /** Channels bridged in one run only. */
    unsigned n_different = 0;
  };

  ClosureComparison
  compare_closures(const TensionResult &run, const TensionResult &reference)
  {
    const double last =
        std::min(run.history.back().strain, reference.history.back().strain) * (1 + 1e-9);
    std::map<unsigned, double> in_run, in_reference;
    for (const auto &[channel, strain] : run.closures)
      if (strain <= last)
        in_run[channel] = strain;
    for (const auto &[channel, strain] : reference.closures)
      if (strain <= last)
        in_reference[channel] = strain;
    ClosureComparison c;
    for (const auto &[channel, strain] : in_run)
    {
      const auto it = in_reference.find(channel);
      if (it == in_reference.end())
        ++c.n_different;
      else
        c.strain_error = std::max(c.strain_error, std::abs(strain - it->second));
    }
    for (const auto &[channel, strain] : in_reference)
      if (in_run.count(channel) == 0)
        ++c.n_different;
    return c;
  }

  // ---------------------------------------------------------------- part 1

  void
  run_reference(const Options &options)
  {
    std::cout << "\n### Reference tension test: 200 grains, g = 0.92, eps_dot = 4e-3 1/s to 4 %, "
                 "default steps (closure 0.2, forward Euler), median of "
              << options.repeat << "\n";
    print_load_average();
    std::cout << "| feeding | wall (s), tessellation + test | tessellation (s) | run_tension_test "
                 "(s) | steps | "
                 "rejected | solves | analyses | analysis (s) | factorization (s) | solve (s) | "
                 "assembly (s) | "
                 "end strain | bridges | ended early |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ofstream csv =
        open_csv(options,
                 "mechanics_reference.csv",
                 "feeding,repeat,wall_s,tessellation_s,test_s,steps,rejected,solves,analyses,"
                 "analysis_s,factorization_s,solve_s,assembly_s,end_strain,bridges");
    std::string notes;
    for (const bool feeding : { true, false })
    {
      std::vector<double> wall, tessellation, test, analysis, factorization, solve, assembly;
      TensionResult last;
      for (unsigned r = 0; r < options.repeat; ++r)
      {
        const auto t0        = Clock::now();
        const Rve rve        = make_rve(200);
        const auto t1        = Clock::now();
        TensionResult result = run_tension_test(rve.topology,
                                                rve.solid,
                                                MechanicsParameters(),
                                                tension(feeding),
                                                StepParameters(),
                                                reference_state(rve.topology));
        const auto t2        = Clock::now();
        wall.push_back(std::chrono::duration<double>(t2 - t0).count());
        tessellation.push_back(std::chrono::duration<double>(t1 - t0).count());
        test.push_back(std::chrono::duration<double>(t2 - t1).count());
        analysis.push_back(result.solver.analysis_seconds);
        factorization.push_back(result.solver.factorization_seconds);
        solve.push_back(result.solver.solve_seconds);
        assembly.push_back(result.assembly_seconds);
        if (csv)
          csv << feeding_name(feeding) << "," << r << "," << wall.back() << ","
              << tessellation.back() << "," << test.back() << "," << result.n_steps << ","
              << result.n_rejected << "," << result.n_solves << "," << result.solver.n_analyses
              << "," << analysis.back() << "," << factorization.back() << "," << solve.back() << ","
              << assembly.back() << "," << end_strain(result) << "," << result.closures.size()
              << "\n";
        last = std::move(result);
      }
      std::printf("| %s | %.3f | %.4f | %.3f | %u | %u | %u | %u | %.4f | %.3f | %.3f | %.3f | "
                  "%.5f | %zu | %s |\n",
                  feeding_name(feeding),
                  median(wall),
                  median(tessellation),
                  median(test),
                  last.n_steps,
                  last.n_rejected,
                  last.n_solves,
                  last.solver.n_analyses,
                  median(analysis),
                  median(factorization),
                  median(solve),
                  median(assembly),
                  end_strain(last),
                  last.closures.size(),
                  last.ended_early ? "yes" : "no");
      std::ostringstream note;
      if (last.ended_early)
        note << "  " << feeding_name(feeding) << " feeding ended early: " << last.end_reason
             << "\n";
      if (feeding)
        note << "  target <= 0.3 s end to end with ideal feeding: "
             << (median(wall) <= 0.3 ? "met" : "MISSED") << " (" << median(wall) << " s, backend "
             << last.solver.backend << ")\n";
      notes += note.str();
    }
    std::cout << "\n" << notes;
    std::fflush(stdout);
  }

  // ---------------------------------------------------------------- part 2

  struct ControlRun
  {
    std::string control, scheme;
    double parameter = 0;
    StepParameters steps;
  };

  std::vector<ControlRun>
  step_controls()
  {
    std::vector<ControlRun> runs;
    for (const double de : { 1e-3, 3e-4, 1e-4 })
    {
      ControlRun r{ "fixed", "euler", de, {} };
      r.steps.control              = StepControl::fixed;
      r.steps.scheme               = TimeScheme::forward_euler;
      r.steps.max_strain_increment = de;
      runs.push_back(r);
    }
    for (const TimeScheme scheme : { TimeScheme::forward_euler, TimeScheme::heun })
      for (const double f : { 0.5, 0.3, 0.2, 0.1, 0.05 })
      {
        ControlRun r{ "closure", scheme == TimeScheme::heun ? "heun" : "euler", f, {} };
        r.steps.control          = StepControl::closure;
        r.steps.scheme           = scheme;
        r.steps.closure_fraction = f;
        runs.push_back(r);
      }
    for (const double tolerance : { 1e-1, 3e-2, 1e-2, 3e-3 })
    {
      ControlRun r{ "adaptive", "heun", tolerance, {} };
      r.steps.control          = StepControl::adaptive;
      r.steps.scheme           = TimeScheme::heun;
      r.steps.tolerance        = tolerance;
      r.steps.closure_fraction = 0.5;
      runs.push_back(r);
    }
    return runs;
  }

  /** Runs @p steps up to @p repeat times (once if a run exceeds 20 s); median wall time. */
  TensionResult
  timed_run(const Rve &rve,
            const bool feeding,
            const StepParameters &steps,
            const unsigned repeat,
            double &wall,
            unsigned &n_runs)
  {
    std::vector<double> times;
    TensionResult result;
    for (unsigned r = 0; r < repeat; ++r)
    {
      const auto t0 = Clock::now();
      result        = run_tension_test(rve.topology,
                                rve.solid,
                                MechanicsParameters(),
                                tension(feeding),
                                steps,
                                reference_state(rve.topology));
      times.push_back(seconds_since(t0));
      if (times.back() > 20)
        break;
    }
    wall   = median(times);
    n_runs = static_cast<unsigned>(times.size());
    return result;
  }

  void
  write_curve(std::ofstream &csv,
              const bool feeding,
              const std::string &run,
              const TensionResult &r)
  {
    if (!csv)
      return;
    for (const TensionRecord &record : r.history)
      csv << feeding_name(feeding) << "," << run << "," << record.strain << "," << record.stress_xx
          << "," << record.n_bridges << "\n";
  }

  void
  run_steps(const Options &options)
  {
    const Rve rve     = make_rve(200);
    std::ofstream csv = open_csv(
        options,
        "mechanics_steps.csv",
        "feeding,control,scheme,parameter,steps,rejected,solves,wall_s,repeats,max_error,"
        "branch_error,closure_strain_error,different_bridges,end_strain,end_strain_error,end");
    std::ofstream curves =
        open_csv(options, "mechanics_curves.csv", "feeding,run,strain,stress_xx,bridges");
    for (const bool feeding : { true, false })
    {
      std::cout << "\n### Work-precision, " << feeding_name(feeding)
                << " feeding: 200 grains, g = 0.92, to 4 % strain; wall = run_tension_test alone, "
                   "median of "
                << options.repeat << " (a run > 20 s once)\n";
      print_load_average();
      // Reference: Heun with a very fine closure bound, checked against twice that bound.
      StepParameters fine;
      fine.scheme           = TimeScheme::heun;
      fine.control          = StepControl::closure;
      fine.closure_fraction = options.reference_fraction;
      double wall_reference = 0, wall_check = 0;
      unsigned runs                 = 0;
      const TensionResult reference = timed_run(rve, feeding, fine, 1, wall_reference, runs);
      StepParameters check          = fine;
      check.closure_fraction        = 2 * options.reference_fraction;
      const TensionResult coarser   = timed_run(rve, feeding, check, 1, wall_check, runs);
      const double e_reference      = end_strain(reference);
      // Without feeding the stress diverges as the RVE approaches locking:
      // the branch error is taken up to 0.9 of the reference's locking strain.
      const double limit         = reference.ended_early ? 0.9 * e_reference : INFINITY;
      const ClosureComparison cc = compare_closures(coarser, reference);
      std::printf(
          "Reference: heun + closure %g: %u steps, %u solves, %.2f s, %zu bridges, end strain "
          "%.7f%s. "
          "Heun + closure %g against it (%u steps, %.2f s): max error %.2e, branch error %.2e%s, "
          "closure strain error %.1e (%u bridges differ), end strain %.7f (difference %.1e).\n\n",
          fine.closure_fraction,
          reference.n_steps,
          reference.n_solves,
          wall_reference,
          reference.closures.size(),
          e_reference,
          reference.ended_early ? " (locked)" : "",
          check.closure_fraction,
          coarser.n_steps,
          wall_check,
          max_error(coarser.history, reference.history),
          branch_error(coarser.history, reference.history, limit),
          reference.ended_early ? " (to 0.9 eps_lock)" : "",
          cc.strain_error,
          cc.n_different,
          end_strain(coarser),
          std::abs(end_strain(coarser) - e_reference));
      {
        std::ostringstream name;
        name << "reference heun closure " << fine.closure_fraction;
        write_curve(curves, feeding, name.str(), reference);
      }
      std::cout << "| control | scheme | parameter | steps | rejected | solves | wall (s) | runs | "
                   "max error | "
                << (reference.ended_early ? "branch error to 0.9 eps_lock" : "branch error")
                << " | closure strain error | bridges differing |"
                << (reference.ended_early ? " locking strain | locking strain error |\n" : "\n")
                << "|---|---|---|---|---|---|---|---|---|---|---|---|"
                << (reference.ended_early ? "---|---|\n" : "\n");
      std::ostringstream notes;
      for (const ControlRun &c : step_controls())
      {
        double wall           = 0;
        const TensionResult r = timed_run(rve, feeding, c.steps, options.repeat, wall, runs);
        const double error    = max_error(r.history, reference.history);
        const double branch   = branch_error(r.history, reference.history, limit);
        const ClosureComparison closures = compare_closures(r, reference);
        const double e                   = end_strain(r);
        std::printf("| %s | %s | %g | %u | %u | %u | %.3f | %u | %.1e | %.1e | %.1e | %u |",
                    c.control.c_str(),
                    c.scheme.c_str(),
                    c.parameter,
                    r.n_steps,
                    r.n_rejected,
                    r.n_solves,
                    wall,
                    runs,
                    error,
                    branch,
                    closures.strain_error,
                    closures.n_different);
        if (reference.ended_early)
          std::printf(" %.6f | %.1e |", e, std::abs(e - e_reference));
        std::printf("\n");
        std::fflush(stdout);
        if (csv)
          csv << feeding_name(feeding) << "," << c.control << "," << c.scheme << "," << c.parameter
              << "," << r.n_steps << "," << r.n_rejected << "," << r.n_solves << "," << wall << ","
              << runs << "," << error << "," << branch << "," << closures.strain_error << ","
              << closures.n_different << "," << e << "," << std::abs(e - e_reference) << ","
              << end_kind(r) << "\n";
        if (end_kind(r) != end_kind(reference))
          notes << "  " << c.control << " " << c.scheme << " " << c.parameter << " ended by '"
                << end_kind(r) << "' (" << r.end_reason << ")\n";
        if ((c.control == "closure" && c.parameter == 0.2) ||
            (c.control == "adaptive" && c.parameter == 1e-2) ||
            (c.control == "fixed" && c.parameter == 1e-3))
        {
          std::ostringstream name;
          name << c.control << " " << c.scheme << " " << c.parameter;
          write_curve(curves, feeding, name.str(), r);
        }
      }
      std::cout << "\n" << notes.str();
    }
  }

  // ---------------------------------------------------------------- part 3

  double
  relative_difference(const std::vector<Point> &a, const std::vector<Point> &reference)
  {
    double difference = 0, size = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      difference = std::max(difference, (a[i] - reference[i]).norm());
      size       = std::max(size, reference[i].norm());
    }
    return difference / size;
  }

  void
  run_constraints(const Options &options)
  {
    std::cout << "\n### Elimination against penalty: one solve on the reference state, tension "
                 "conditions "
                 "(P_0 = 0), backend automatic; time per solve = median of "
              << options.repeat << " after a first solve (which includes the analysis)\n";
    print_load_average();
    std::cout << "| grains | feeding | constraints | backend | unknowns | velocity rel. diff | "
                 "right reaction rel. diff | "
                 "backward error | first solve (s) | time per solve (s) |\n"
                 "|---|---|---|---|---|---|---|---|---|---|\n";
    std::ofstream csv =
        open_csv(options,
                 "mechanics_constraints.csv",
                 "grains,feeding,constraints,penalty_factor,backend,unknowns,velocity_difference,"
                 "reaction_difference,backward_error,first_solve_s,solve_s");
    for (const unsigned n : { 200u, 20000u })
    {
      const Rve rve            = make_rve(n);
      const NetworkState state = reference_state(rve.topology);
      for (const bool feeding : { true, false })
      {
        const BoundaryConditions conditions =
            tension_conditions(rve.topology.box, tension(feeding));
        NetworkSolution reference;
        for (const double factor : { 0.0, 1e8, 1e10, 1e14 })
        {
          MechanicsParameters p;
          p.constraints = factor == 0 ? ConstraintMethod::elimination : ConstraintMethod::penalty;
          p.penalty_factor = factor;
          NetworkSystem system(rve.topology, rve.solid, p);
          auto t0                  = Clock::now();
          NetworkSolution solution = system.solve(state, conditions);
          const double first       = seconds_since(t0);
          std::vector<double> times;
          for (unsigned r = 0; r < options.repeat; ++r)
          {
            t0       = Clock::now();
            solution = system.solve(state, conditions);
            times.push_back(seconds_since(t0));
          }
          if (factor == 0)
            reference = solution;
          const double dv = relative_difference(solution.grain_velocity, reference.grain_velocity);
          const double right_reference =
              reference.side_reaction[static_cast<unsigned>(Side::right)];
          const double dr = std::abs(solution.side_reaction[static_cast<unsigned>(Side::right)] -
                                     right_reference) /
                            std::abs(right_reference);
          std::ostringstream name;
          if (factor == 0)
            name << "elimination";
          else
            name << "penalty " << factor;
          std::printf("| %u | %s | %s | %s | %u | %.1e | %.1e | %.1e | %.4f | %.4f |\n",
                      n,
                      feeding_name(feeding),
                      name.str().c_str(),
                      system.solver_statistics().backend.c_str(),
                      system.n_unknowns(),
                      dv,
                      dr,
                      solution.backward_error,
                      first,
                      median(times));
          std::fflush(stdout);
          if (csv)
            csv << n << "," << feeding_name(feeding) << ","
                << (factor == 0 ? "elimination" : "penalty") << "," << factor << ","
                << system.solver_statistics().backend << "," << system.n_unknowns() << "," << dv
                << "," << dr << "," << solution.backward_error << "," << first << ","
                << median(times) << "\n";
        }
      }
    }
  }

  // ---------------------------------------------------------------- part 4

  SolverBackend
  parse_backend(const std::string &name)
  {
    for (const SolverBackend b : { SolverBackend::automatic,
                                   SolverBackend::mumps,
                                   SolverBackend::klu,
                                   SolverBackend::umfpack })
      if (to_string(b) == name)
        return b;
    throw std::invalid_argument("unknown backend '" + name + "' (automatic, mumps, klu, umfpack)");
  }

  /**
   * One configuration: tessellate, one warm-up solve (analysis and first
   * factorization), then @p repeat solves on the same pattern. Prints one
   * "RESULT key=value ..." line with medians.
   */
  void
  run_one_step(const unsigned n,
               const SolverBackend backend,
               const MatrixSymmetry symmetry,
               const unsigned repeat)
  {
    auto t0                   = Clock::now();
    const Rve rve             = make_rve(n);
    const double tessellation = seconds_since(t0);
    MechanicsParameters p;
    p.solver.backend  = backend;
    p.solver.symmetry = symmetry;
    NetworkSystem system(rve.topology, rve.solid, p);
    const BoundaryConditions conditions = tension_conditions(rve.topology.box, tension(true));
    const NetworkState state            = reference_state(rve.topology);
    t0                                  = Clock::now();
    NetworkSolution solution            = system.solve(state, conditions);
    const double first                  = seconds_since(t0);
    const double analysis               = system.solver_statistics().analysis_seconds;
    const double first_factorization    = system.solver_statistics().factorization_seconds;
    std::vector<double> wall, factorization, solve, assembly, analysis_after;
    // A configuration whose first solve took more than 20 s is timed once.
    const unsigned n_runs = first > 20 ? 1 : repeat;
    for (unsigned r = 0; r < n_runs; ++r)
    {
      const SolverStatistics before = system.solver_statistics();
      const double assembly_before  = system.assembly_seconds();
      const auto phases_before      = system.phase_times();
      t0                            = Clock::now();
      system.solve(state, conditions, {}, solution); // into the kept solution, as a time loop does
      wall.push_back(seconds_since(t0));
      const SolverStatistics &after = system.solver_statistics();
      factorization.push_back(after.factorization_seconds - before.factorization_seconds);
      solve.push_back(after.solve_seconds - before.solve_seconds);
      analysis_after.push_back(after.analysis_seconds - before.analysis_seconds);
      assembly.push_back(system.assembly_seconds() - assembly_before);
      const auto &phases = system.phase_times();
      std::printf("PHASES n=%u layout=%.4g elements=%.4g scaling=%.4g balances=%.4g\n",
                  n,
                  phases.layout - phases_before.layout,
                  phases.elements - phases_before.elements,
                  phases.scaling - phases_before.scaling,
                  phases.balances - phases_before.balances);
    }
    std::printf(
        "RESULT n=%u backend=%s symmetry=%s unknowns=%u nnz=%ld tessellation=%.6g first=%.6g "
        "analysis=%.6g "
        "first_factorization=%.6g wall=%.6g factorization=%.6g solve=%.6g assembly=%.6g "
        "analysis_after=%.6g "
        "analyses=%u repeats=%u backward_error=%.3g rss_mib=%.1f mumps_factorization_mb=%.0f\n",
        n,
        system.solver_statistics().backend.c_str(),
        symmetry == MatrixSymmetry::symmetric_indefinite ? "symmetric" : "unsymmetric",
        system.n_unknowns(),
        static_cast<long>(system.scaled_matrix().nonZeros()),
        tessellation,
        first,
        analysis,
        first_factorization,
        median(wall),
        median(factorization),
        median(solve),
        median(assembly),
        median(analysis_after),
        system.solver_statistics().n_analyses,
        n_runs,
        solution.backward_error,
        peak_rss_mib(),
        system.solver_statistics().last_factorization_memory_mib);
    std::fflush(stdout);
  }

  std::string
  self_path()
  {
    return std::filesystem::read_symlink("/proc/self/exe").string();
  }

  /** Runs `bench_mechanics step ...` in a child process; empty map if it failed. */
  std::map<std::string, std::string>
  run_child_step(const unsigned n,
                 const std::string &backend,
                 const std::string &symmetry,
                 const unsigned repeat)
  {
    std::ostringstream command;
    command << "'" << self_path() << "' step " << n << " " << backend << " " << symmetry << " "
            << repeat << " 2>&1";
    std::fflush(stdout);
    FILE *pipe = popen(command.str().c_str(), "r");
    std::map<std::string, std::string> values;
    if (!pipe)
      return values;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe))
    {
      const std::string line = buffer;
      if (line.rfind("RESULT ", 0) != 0)
      {
        std::cout << "  (child, N = " << n << ", " << backend << ", " << symmetry << "): " << line;
        continue;
      }
      std::istringstream in(line.substr(7));
      std::string item;
      while (in >> item)
      {
        const std::size_t eq = item.find('=');
        if (eq != std::string::npos)
          values[item.substr(0, eq)] = item.substr(eq + 1);
      }
    }
    const int status = pclose(pipe);
    if (status != 0)
      std::cout << "  (child, N = " << n << ", " << backend << ", " << symmetry
                << " exited with status " << status << ")\n";
    return values;
  }

  double
  value(const std::map<std::string, std::string> &values, const std::string &key)
  {
    const auto it = values.find(key);
    return it == values.end() ? NAN : std::stod(it->second);
  }

  void
  print_step_row(const std::map<std::string, std::string> &v, std::ofstream &csv)
  {
    const double wall          = value(v, "wall");
    const double factorization = value(v, "factorization");
    std::printf("| %s | %s | %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.0f %% | %.0f "
                "| %.1e |\n",
                v.at("n").c_str(),
                v.at("backend").c_str(),
                v.at("symmetry").c_str(),
                v.at("unknowns").c_str(),
                v.at("nnz").c_str(),
                value(v, "analysis"),
                factorization,
                value(v, "solve"),
                value(v, "assembly"),
                wall,
                v.at("repeats").c_str(),
                100 * (wall - factorization) / wall,
                value(v, "rss_mib"),
                value(v, "backward_error"));
    std::fflush(stdout);
    if (csv)
      csv << v.at("n") << "," << v.at("backend") << "," << v.at("symmetry") << ","
          << v.at("unknowns") << "," << v.at("nnz") << "," << v.at("tessellation") << ","
          << v.at("first") << "," << v.at("analysis") << "," << v.at("first_factorization") << ","
          << v.at("factorization") << "," << v.at("solve") << "," << v.at("assembly") << ","
          << v.at("wall") << "," << v.at("repeats") << "," << v.at("analysis_after") << ","
          << v.at("rss_mib") << "," << v.at("backward_error") << "\n";
  }

  const char *step_header = "| grains | backend | symmetry | unknowns | nnz | analysis (s) | "
                            "factorization (s) | solve (s) | "
                            "assembly + geometry (s) | step (s) | runs | outside factorization | "
                            "peak RSS (MiB) | backward error |\n"
                            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

  const char *step_csv_header =
      "grains,backend,symmetry,unknowns,nnz,tessellation_s,first_solve_s,analysis_s,"
      "first_factorization_s,factorization_s,solve_s,assembly_s,step_s,repeats,"
      "analysis_per_step_s,peak_rss_mib,backward_error";

  /** Least-squares slope of log(y) against log(x). */
  double
  log_log_slope(const std::vector<double> &x, const std::vector<double> &y)
  {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      mx += std::log(x[i]) / x.size();
      my += std::log(y[i]) / y.size();
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
      sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    }
    return sxy / sxx;
  }

  void
  run_million(const Options &options, const std::string &backend)
  {
    std::cout << "\n### 10^6 grains, one step after the warm-up solve, " << backend << "\n";
    print_load_average();
    std::ofstream csv = open_csv(options, "mechanics_million.csv", step_csv_header);
    const auto v      = run_child_step(1000000, backend, "symmetric", 1);
    if (v.empty())
    {
      std::cout << "the 10^6-grain run failed (see the child's output above)\n";
      return;
    }
    std::cout << step_header;
    print_step_row(v, csv);
    std::printf("\n  tessellation %.1f s, first solve (with analysis) %.1f s; target peak RSS < 8 "
                "GB: %s (%.2f GiB)\n",
                value(v, "tessellation"),
                value(v, "first"),
                value(v, "rss_mib") < 8 * 1000 * 1000 * 1000. / (1024 * 1024) ? "met" : "MISSED",
                value(v, "rss_mib") / 1024);
  }

  void
  run_scaling(const Options &options)
  {
    std::cout << "\n### Time per step: one NetworkSystem::solve on the reference state, tension "
                 "conditions "
                 "(ideal feeding), after a warm-up solve; median of "
              << options.repeat << "; each configuration in its own process\n";
    print_load_average();
    std::cout << step_header;
    std::ofstream csv = open_csv(options, "mechanics_scaling.csv", step_csv_header);
    std::map<std::string, std::vector<double>> sizes, steps;
    std::map<std::string, std::map<std::string, std::string>> largest;
    for (const unsigned n : options.sizes)
    {
      std::vector<std::pair<std::string, std::string>> configurations = {
        { "klu", "symmetric" }, { "mumps", "symmetric" }
      };
      if (n == 20000)
        configurations.emplace_back("mumps", "unsymmetric");
      for (const auto &[backend, symmetry] : configurations)
      {
        const auto v = run_child_step(n, backend, symmetry, options.repeat);
        if (v.empty())
        {
          std::printf("| %u | %s | %s | failed |\n", n, backend.c_str(), symmetry.c_str());
          continue;
        }
        print_step_row(v, csv);
        if (symmetry == "symmetric")
        {
          sizes[backend].push_back(n);
          steps[backend].push_back(value(v, "wall"));
          largest[backend] = v;
        }
      }
    }
    std::cout << "\n";
    std::string fastest;
    double fastest_step = INFINITY;
    for (const auto &[backend, x] : sizes)
    {
      if (x.size() < 2)
        continue;
      const std::vector<double> &y = steps[backend];
      std::printf("  %s: time per step ~ N^%.2f (least squares over N = %g..%g); N^%.2f from the "
                  "last two sizes\n",
                  backend.c_str(),
                  log_log_slope(x, y),
                  x.front(),
                  x.back(),
                  std::log(y[y.size() - 1] / y[y.size() - 2]) /
                      std::log(x[x.size() - 1] / x[x.size() - 2]));
      if (y.back() < fastest_step)
      {
        fastest_step = y.back();
        fastest      = backend;
      }
    }
    if (!options.million || fastest.empty())
      return;
    // Estimate the 10^6 run from the largest size measured: tessellation ~ N^1.1,
    // the solver parts with the measured exponent.
    const auto &v      = largest[fastest];
    const double n     = value(v, "n");
    const double ratio = 1e6 / n;
    const double slope = log_log_slope(sizes[fastest], steps[fastest]);
    const double estimate =
        value(v, "tessellation") * std::pow(ratio, 1.1) +
        (value(v, "first") + 2 * value(v, "wall")) * std::pow(ratio, std::max(slope, 1.0));
    std::printf("  estimated 10^6-grain run with %s: %.0f s\n", fastest.c_str(), estimate);
    if (estimate > 180)
    {
      std::printf("  skipped: more than 3 minutes\n");
      return;
    }
    run_million(options, fastest);
  }

  // ---------------------------------------------------------------- driver

  /** `all`: each part in a process of its own (MUMPS initializes MPI, and peak RSS is per process).
   */
  int
  run_all(const std::vector<std::string> &forwarded)
  {
    int status = 0;
    for (const char *part : { "reference", "steps", "constraints", "scaling" })
    {
      std::ostringstream command;
      command << "'" << self_path() << "' " << part;
      for (const std::string &a : forwarded)
        command << " '" << a << "'";
      std::fflush(stdout);
      const int s = std::system(command.str().c_str());
      if (s != 0)
      {
        std::cout << "bench_mechanics " << part << " failed (status " << s << ")\n";
        status = 1;
      }
    }
    return status;
  }
} // namespace

int
main(int argc, char **argv)
{
  Options options;
  std::vector<std::string> forwarded;
  try
  {
    for (int k = 1; k < argc; ++k)
    {
      const std::string a = argv[k];
      if (a == "--repeat" && k + 1 < argc)
      {
        options.repeat = std::stoul(argv[++k]);
        forwarded.insert(forwarded.end(), { a, argv[k] });
      }
      else if (a == "--csv" && k + 1 < argc)
      {
        options.csv_directory = argv[++k];
        forwarded.insert(forwarded.end(), { a, argv[k] });
      }
      else if (a == "--reference" && k + 1 < argc)
      {
        options.reference_fraction = std::stod(argv[++k]);
        forwarded.insert(forwarded.end(), { a, argv[k] });
      }
      else if (a == "--backend" && k + 1 < argc)
        options.million_backend = parse_backend(argv[++k]);
      else if (a == "--no-million")
      {
        options.million = false;
        forwarded.push_back(a);
      }
      else if (a == "--sizes")
      {
        options.sizes.clear();
        forwarded.push_back(a);
        while (k + 1 < argc && std::isdigit(static_cast<unsigned char>(argv[k + 1][0])))
        {
          options.sizes.push_back(std::stoul(argv[++k]));
          forwarded.push_back(argv[k]);
        }
      }
      else if (k == 1 && a[0] != '-')
        options.mode = a;
      else
        options.positional.push_back(a);
    }
    if (options.mode == "all")
      return run_all(forwarded);
    if (options.mode == "reference")
      run_reference(options);
    else if (options.mode == "steps")
      run_steps(options);
    else if (options.mode == "constraints")
      run_constraints(options);
    else if (options.mode == "scaling")
      run_scaling(options);
    else if (options.mode == "million")
      run_million(options,
                  to_string(options.million_backend == SolverBackend::automatic
                                ? SolverBackend::mumps
                                : options.million_backend));
    else if (options.mode == "step" && options.positional.size() == 4)
      run_one_step(std::stoul(options.positional[0]),
                   parse_backend(options.positional[1]),
                   options.positional[2] == "unsymmetric" ? MatrixSymmetry::unsymmetric
                                                          : MatrixSymmetry::symmetric_indefinite,
                   std::stoul(options.positional[3]));
    else
    {
      std::cerr << "usage: bench_mechanics [all|reference|steps|constraints|scaling|million] "
                   "[--repeat R] "
                   "[--csv DIR] [--sizes N...] [--no-million] [--backend B] [--reference F]\n"
                   "       bench_mechanics step N BACKEND symmetric|unsymmetric R\n";
      return 2;
    }
  }
  catch (const std::exception &e)
  {
    std::cerr << "bench_mechanics " << options.mode << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
