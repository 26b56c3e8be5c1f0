#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <micro/base/format.h>
#include <micro/output/atomic_file.h>
#include <micro/output/error_bar_plot.h>

#include <coupling/rve/rve_scene.h>
#include <coupling/rve/sweep.h>
#include <coupling/rve/sweep_statistics.h>
#include <coupling/scene/json_text.h>
#include <coupling/scene/output_directory.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <streambuf>
#include <thread>
#include <vector>

namespace hottear::coupling
{
  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    /** One swept parameter: its Sweep entry, the scene entry it sets, its values. */
    struct Axis
    {
      std::string sweep_entry;
      std::string section, entry;
      /** Column name in the tables. */
      std::string column;
      /** Values as written (the scene's single value when the list is empty). */
      std::vector<std::string> values;
      bool swept = false;
      /** Numeric axis (plotted along x); feeding is not. */
      bool numeric = true;
    };

    struct Sweep
    {
      /** Solid fraction, seed, feeding, strain rate, pressure, number of grains. */
      std::vector<Axis> axes;
      unsigned n_threads = 1;
      std::vector<double> report_strains;
      double departure_threshold         = 0.1;
      DepartureMeasure departure_measure = DepartureMeasure::relative;
    };

    constexpr std::size_t seed_axis = 1;

    struct Case
    {
      unsigned index = 0;
      /** Index into each axis's values. */
      std::vector<std::size_t> choice;
      std::string directory;
      CommandLine command_line;
      std::string label;
    };

    struct CaseResult
    {
      bool ok = false;
      std::string error;
      double seconds = 0;
      std::vector<std::pair<std::string, double>> quantities;
      std::string log;
    };

    std::string
    case_name(const unsigned index)
    {
      std::ostringstream s;
      s << "case_" << std::setw(3) << std::setfill('0') << index;
      return s.str();
    }

    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    }

    /**
     * std::cout for the worker threads: each case's screen output goes to
     * its own buffer (written to case_NNN/log.txt); other threads write
     * to the console, one character run at a time under a lock.
     */
    class RoutedBuffer : public std::streambuf
    {
    public:
      explicit RoutedBuffer(std::streambuf *console) : console(console) {}

      static thread_local std::string *sink;

      std::mutex lock;

    protected:
      int
      overflow(const int c) override
      {
        if (c == traits_type::eof())
          return 0;
        const char ch = static_cast<char>(c);
        xsputn(&ch, 1);
        return c;
      }

      std::streamsize
      xsputn(const char *s, const std::streamsize n) override
      {
        if (sink)
          sink->append(s, n);
        else
        {
          std::lock_guard<std::mutex> guard(lock);
          console->sputn(s, n);
        }
        return n;
      }

      int
      sync() override
      {
        if (!sink)
        {
          std::lock_guard<std::mutex> guard(lock);
          console->pubsync();
        }
        return 0;
      }

    private:
      std::streambuf *console;
    };

    thread_local std::string *RoutedBuffer::sink = nullptr;

    /** Installs a RoutedBuffer in std::cout for its lifetime. */
    class RouteCout
    {
    public:
      RouteCout() : original(std::cout.rdbuf()), routed(original) { std::cout.rdbuf(&routed); }
      ~RouteCout() { std::cout.rdbuf(original); }

      /** Writes a whole line to the console (not to a case's log). */
      void
      say(const std::string &line)
      {
        std::lock_guard<std::mutex> guard(routed.lock);
        original->sputn(line.data(), line.size());
        original->pubsync();
      }

    private:
      std::streambuf *original;
      RoutedBuffer routed;
    };

    Sweep
    parse_sweep(dealii::ParameterHandler &prm, const std::string &origin)
    {
      const auto fail = [&](const std::string &message)
      { throw SceneError("Scene '" + origin + "': " + message); };
      Sweep sweep;
      const auto make_axis =
          [](const char *sweep_entry, const char *section, const char *entry, const char *column)
      {
        Axis a;
        a.sweep_entry = sweep_entry;
        a.section     = section;
        a.entry       = entry;
        a.column      = column;
        return a;
      };
      sweep.axes = {
        make_axis("Solid fractions", "Solidification", "Solid fraction", "solid_fraction"),
        make_axis("Seeds", "Microstructure", "Seed", "seed"),
        make_axis("Feeding modes", "Load", "Feeding", "feeding"),
        make_axis("Strain rates", "Load", "Strain rate", "strain_rate_per_s"),
        make_axis("Pressures", "Load", "Pressure", "pressure_Pa"),
        make_axis("Numbers of grains", "Microstructure", "Number of grains", "n_grains")
      };
      sweep.axes[2].numeric = false;
      prm.enter_subsection("Sweep");
      for (Axis &axis : sweep.axes)
      {
        const std::string text = prm.get(axis.sweep_entry);
        for (const std::string &value : dealii::Utilities::split_string_list(text, ','))
          axis.values.push_back(trim(value));
        axis.swept = !axis.values.empty();
      }
      const unsigned threads = prm.get_integer("Threads");
      for (const std::string &value :
           dealii::Utilities::split_string_list(prm.get("Report strains"), ','))
        sweep.report_strains.push_back(std::stod(value));
      sweep.departure_threshold = prm.get_double("Departure threshold");
      sweep.departure_measure   = prm.get("Departure measure") == "initial ratio"
                                      ? DepartureMeasure::initial_ratio
                                      : DepartureMeasure::relative;
      prm.leave_subsection();

      for (Axis &axis : sweep.axes)
      {
        const std::string entry = "Sweep/" + axis.sweep_entry;
        for (std::size_t k = 0; k < axis.values.size(); ++k)
        {
          const std::string &v = axis.values[k];
          if (v.empty())
            fail(entry + " has an empty value (position " + std::to_string(k + 1) +
                 "): give a comma-separated list such as 0.92, 0.94.");
          for (std::size_t j = 0; j < k; ++j)
            if (axis.values[j] == v)
              fail(entry + " lists " + v +
                   " twice: each value runs once (use Sweep/Seeds for repetitions).");
          if (!axis.numeric)
            continue;
          const double x = std::stod(v);
          if (axis.column == "solid_fraction" && !(x > 0 && x < 1))
            fail(entry + " = " + v + ": each solid fraction must lie in (0, 1).");
          if (axis.column == "strain_rate_per_s" && !(x > 0))
            fail(entry + " = " + v + ": each strain rate must be positive (1/s).");
          if (axis.column == "n_grains" && !(x >= 1))
            fail(entry + " = " + v + ": each number of grains must be at least 1.");
        }
        if (!axis.swept)
        {
          prm.enter_subsection(axis.section);
          axis.values = { prm.get(axis.entry) };
          prm.leave_subsection();
        }
      }
      for (const double e : sweep.report_strains)
        if (!(e > 0))
          fail("Sweep/Report strains = " + micro::format_number(e) +
               ": each strain must be positive.");
      if (!(sweep.departure_threshold > 0))
        fail("Sweep/Departure threshold = " + micro::format_number(sweep.departure_threshold) +
             ": it must be positive (a relative difference of stress).");
      sweep.n_threads = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
      return sweep;
    }

    /** The cartesian product, the seed varying fastest, then in the order of the axes from the
     * last. */
    std::vector<Case>
    make_cases(const Sweep &sweep,
               const CommandLine &command_line,
               const std::string &root,
               const bool force_klu)
    {
      std::vector<std::size_t> order = { 0, 5, 3, 4, 2, seed_axis };
      std::vector<Case> cases;
      std::vector<std::size_t> choice(sweep.axes.size(), 0);
      while (true)
      {
        Case c;
        c.index                         = static_cast<unsigned>(cases.size());
        c.choice                        = choice;
        c.directory                     = case_name(c.index);
        c.command_line                  = command_line;
        c.command_line.output_directory = root + "/" + c.directory;
        for (std::size_t a = 0; a < sweep.axes.size(); ++a)
        {
          const Axis &axis = sweep.axes[a];
          c.command_line.overrides.emplace_back(axis.section + "/" + axis.entry,
                                                axis.values[choice[a]]);
          c.command_line.overrides.emplace_back("Sweep/" + axis.sweep_entry, "");
          if (axis.swept)
            c.label += (c.label.empty() ? "" : ", ") + axis.entry + " = " + axis.values[choice[a]];
        }
        if (force_klu)
          c.command_line.overrides.emplace_back("Solver/Backend", "klu");
        cases.push_back(c);
        // Advance like an odometer, the last of order fastest.
        std::size_t k = order.size();
        while (k > 0)
        {
          const std::size_t a = order[k - 1];
          if (++choice[a] < sweep.axes[a].values.size())
            break;
          choice[a] = 0;
          --k;
        }
        if (k == 0)
          break;
      }
      return cases;
    }

    double
    json_value(const boost::property_tree::ptree &tree, const std::string &key, bool &present)
    {
      const auto value = tree.get_optional<std::string>(key);
      present          = bool(value);
      if (!value)
        return nan;
      try
      {
        return std::stod(*value);
      }
      catch (const std::exception &)
      {
        return nan; // null: e.g. gs_1pct_isolated never reached
      }
    }

    std::string
    strain_tag(const double strain)
    {
      std::ostringstream s;
      s << strain;
      return s.str();
    }

    /** Reads what a finished case wrote into @p result.quantities. */
    void
    collect(const Sweep &sweep, const std::string &directory, CaseResult &result)
    {
      boost::property_tree::ptree summary;
      boost::property_tree::read_json(directory + "/summary.json", summary);
      auto &q                     = result.quantities;
      bool present                = false;
      const std::string load_case = summary.get<std::string>("load_case", "none");
      if (load_case == "tension")
      {
        const StressCurve first = read_stress_curve(directory + "/history.csv");
        const bool both = summary.get_optional<std::string>("final_strain_no_feeding").has_value();
        std::optional<StressCurve> second;
        if (both)
          second = read_stress_curve(directory + "/history_no_feeding.csv");
        for (const double e : sweep.report_strains)
          q.emplace_back("stress_xx_Pa_at_" + strain_tag(e), stress_at(first, e));
        if (second)
        {
          for (const double e : sweep.report_strains)
            q.emplace_back("stress_xx_no_feeding_Pa_at_" + strain_tag(e), stress_at(*second, e));
          q.emplace_back(
              "onset_strain",
              departure_strain(first, *second, sweep.departure_threshold, sweep.departure_measure));
        }
        q.emplace_back("final_strain", json_value(summary, "final_strain", present));
        if (both)
          q.emplace_back("final_strain_no_feeding",
                         json_value(summary, "final_strain_no_feeding", present));
      }
      for (const char *key : { "K_xx_m2",
                               "K_yy_m2",
                               "gs_1pct_isolated",
                               "strain_first_pore",
                               "strain_first_pore_no_feeding" })
      {
        const double value = json_value(summary, key, present);
        if (present)
          q.emplace_back(key, value);
      }
    }

    std::string
    csv_number(const double value)
    {
      if (!std::isfinite(value))
        return "";
      std::ostringstream s;
      s.precision(10);
      s << value;
      return s.str();
    }

    /** One parameter combination without the seed, and its cases. */
    struct Group
    {
      std::vector<std::size_t> choice;
      std::vector<unsigned> cases;
      std::map<std::string, SampleStatistics> statistics;
    };

    void
    write_tables(const Sweep &sweep,
                 const std::vector<Case> &cases,
                 const std::vector<CaseResult> &results,
                 OutputDirectory &output)
    {
      // Quantities in order of first appearance.
      std::vector<std::string> names;
      for (const CaseResult &r : results)
        for (const auto &[name, value] : r.quantities)
          if (std::find(names.begin(), names.end(), name) == names.end())
            names.push_back(name);
      const auto value_of = [&](const CaseResult &r, const std::string &name)
      {
        for (const auto &[n, v] : r.quantities)
          if (n == name)
            return v;
        return nan;
      };

      {
        micro::AtomicFile file(output.file("sweep_cases.csv"));
        auto &out = file.stream();
        out << "case,directory";
        for (const Axis &axis : sweep.axes)
          out << ',' << axis.column;
        out << ",status,run_time_s";
        for (const std::string &name : names)
          out << ',' << name;
        out << '\n';
        for (const Case &c : cases)
        {
          const CaseResult &r = results[c.index];
          out << c.index << ',' << c.directory;
          for (std::size_t a = 0; a < sweep.axes.size(); ++a)
            out << ',' << sweep.axes[a].values[c.choice[a]];
          std::string status = r.ok ? "ok" : "failed: " + r.error;
          std::replace(status.begin(), status.end(), ',', ';');
          std::replace(status.begin(), status.end(), '\n', ' ');
          out << ',' << status << ',' << csv_number(r.seconds);
          for (const std::string &name : names)
            out << ',' << csv_number(value_of(r, name));
          out << '\n';
        }
        file.commit();
      }

      std::vector<Group> groups;
      for (const Case &c : cases)
      {
        std::vector<std::size_t> key = c.choice;
        key[seed_axis]               = 0;
        auto g                       = std::find_if(
            groups.begin(), groups.end(), [&](const Group &x) { return x.choice == key; });
        if (g == groups.end())
        {
          groups.push_back({ key, {}, {} });
          g = groups.end() - 1;
        }
        if (results[c.index].ok)
          g->cases.push_back(c.index);
      }
      for (Group &g : groups)
        for (const std::string &name : names)
        {
          std::vector<double> values;
          for (const unsigned c : g.cases)
            values.push_back(value_of(results[c], name));
          g.statistics[name] = sample_statistics(values);
        }

      const auto axis_columns = [&](std::ostream &out, const Group &g)
      {
        for (std::size_t a = 0; a < sweep.axes.size(); ++a)
          if (a != seed_axis)
            out << sweep.axes[a].values[g.choice[a]] << ',';
      };
      {
        micro::AtomicFile file(output.file("sweep_summary.csv"));
        auto &out = file.stream();
        for (std::size_t a = 0; a < sweep.axes.size(); ++a)
          if (a != seed_axis)
            out << sweep.axes[a].column << ',';
        out << "quantity,n,mean,standard_deviation,ci95_half_width,ci95_low,ci95_high\n";
        for (const Group &g : groups)
          for (const std::string &name : names)
          {
            const SampleStatistics &s = g.statistics.at(name);
            axis_columns(out, g);
            out << name << ',' << s.n << ',' << csv_number(s.mean) << ','
                << csv_number(s.standard_deviation) << ',' << csv_number(s.ci95_half_width) << ','
                << csv_number(s.mean - s.ci95_half_width) << ','
                << csv_number(s.mean + s.ci95_half_width) << '\n';
          }
        file.commit();
      }
      {
        micro::AtomicFile file(output.file("sweep_summary.json"));
        auto &out = file.stream();
        out << "{\n  \"n_cases\": " << cases.size() << ",\n  \"n_groups\": " << groups.size()
            << ",\n  \"confidence\": \"95 % two-sided, Student t with n - 1 degrees of freedom "
               "over the seeds; "
               "null for n < 2\",\n  \"departure_threshold\": "
            << json_number(sweep.departure_threshold) << ",\n  \"departure_measure\": \""
            << (sweep.departure_measure == DepartureMeasure::relative ? "relative"
                                                                      : "initial ratio")
            << "\",\n  \"groups\": [\n";
        for (std::size_t k = 0; k < groups.size(); ++k)
        {
          const Group &g = groups[k];
          out << "    {\n      \"parameters\": {";
          const char *separator = " ";
          for (std::size_t a = 0; a < sweep.axes.size(); ++a)
            if (a != seed_axis)
            {
              const std::string &v = sweep.axes[a].values[g.choice[a]];
              out << separator << json_string(sweep.axes[a].column) << ": "
                  << (sweep.axes[a].numeric ? v : json_string(v));
              separator = ", ";
            }
          out << " },\n      \"n_seeds\": " << g.cases.size() << ",\n      \"cases\": [";
          for (std::size_t j = 0; j < g.cases.size(); ++j)
            out << (j ? ", " : "") << g.cases[j];
          out << "],\n      \"quantities\": {\n";
          for (std::size_t j = 0; j < names.size(); ++j)
          {
            const SampleStatistics &s = g.statistics.at(names[j]);
            const bool interval       = std::isfinite(s.ci95_half_width);
            out << "        " << json_string(names[j]) << ": { \"n\": " << s.n
                << ", \"mean\": " << json_number(s.mean)
                << ", \"standard_deviation\": " << json_number(s.standard_deviation)
                << ", \"ci95_half_width\": " << json_number(s.ci95_half_width) << ", \"ci95\": "
                << (interval ? "[" + json_number(s.mean - s.ci95_half_width) + ", " +
                                   json_number(s.mean + s.ci95_half_width) + "]"
                             : std::string("null"))
                << " }" << (j + 1 < names.size() ? "," : "") << "\n";
          }
          out << "      }\n    }" << (k + 1 < groups.size() ? "," : "") << "\n";
        }
        out << "  ]\n}\n";
        file.commit();
      }

      // Plots: each quantity against the first numeric swept parameter
      // (seeds aside), one curve per combination of the others.
      std::size_t x_axis = sweep.axes.size();
      for (const std::size_t a : { std::size_t(0), std::size_t(5), std::size_t(3), std::size_t(4) })
        if (sweep.axes[a].values.size() > 1)
        {
          x_axis = a;
          break;
        }
      if (x_axis == sweep.axes.size())
        return;
      static const char *const colours[] = { "#1f4e9e", "#c0392b", "#27ae60",
                                             "#8e44ad", "#d35400", "#2c3e50" };
      for (const std::string &name : names)
      {
        std::vector<micro::ErrorBarCurve> curves;
        std::vector<std::vector<std::size_t>> keys;
        for (const Group &g : groups)
        {
          std::vector<std::size_t> key = g.choice;
          key[x_axis]                  = 0;
          auto at                      = std::find(keys.begin(), keys.end(), key);
          if (at == keys.end())
          {
            keys.push_back(key);
            curves.emplace_back();
            micro::ErrorBarCurve &c = curves.back();
            c.colour                = colours[(keys.size() - 1) % 6];
            for (std::size_t a = 0; a < sweep.axes.size(); ++a)
              if (a != seed_axis && a != x_axis && sweep.axes[a].swept)
                c.label += (c.label.empty() ? "" : ", ") + sweep.axes[a].entry + " = " +
                           sweep.axes[a].values[key[a]];
            if (c.label.empty())
              c.label = "mean over seeds";
            at = keys.end() - 1;
          }
          micro::ErrorBarCurve &c   = curves[at - keys.begin()];
          const SampleStatistics &s = g.statistics.at(name);
          c.x.push_back(std::stod(sweep.axes[x_axis].values[g.choice[x_axis]]));
          c.y.push_back(s.mean);
          c.half_width.push_back(s.ci95_half_width);
        }
        // Nothing to plot (e.g. gs_1pct_isolated never reached); logarithmic over decades.
        double lo = std::numeric_limits<double>::infinity(), hi = 0;
        bool any = false;
        for (const micro::ErrorBarCurve &c : curves)
          for (const double y : c.y)
            if (std::isfinite(y))
            {
              any = true;
              if (y > 0)
                lo = std::min(lo, y), hi = std::max(hi, y);
            }
        if (!any)
          continue;
        bool all_positive = true;
        for (const micro::ErrorBarCurve &c : curves)
          for (const double y : c.y)
            all_positive = all_positive && !(y <= 0);
        const bool log_y = all_positive && hi > 0 && hi / lo > 30;
        micro::write_error_bar_svg(curves,
                                   sweep.axes[x_axis].column,
                                   name,
                                   name + " against " + sweep.axes[x_axis].column +
                                       " (mean, 95 % CI over seeds)",
                                   output.file("sweep_" + name + ".svg"),
                                   log_y);
      }
    }
  } // namespace

  void
  declare_sweep_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::List;
    prm.enter_subsection("Sweep");
    const unsigned big = std::numeric_limits<unsigned>::max();
    prm.declare_entry(
        "Solid fractions",
        "",
        List(Double(0, 1), 0, big),
        "Solid fractions to sweep (Solidification/Solid fraction), comma-separated, each in "
        "(0, 1); empty: the scene's single value. A non-empty list in this subsection makes "
        "`hottear rve` run the cartesian product of the lists, each case in case_NNN/.");
    prm.declare_entry(
        "Seeds",
        "",
        List(Integer(0), 0, big),
        "Seeds to sweep (Microstructure/Seed): the repetitions over which the mean and the 95 % "
        "confidence interval are taken.");
    prm.declare_entry(
        "Feeding modes",
        "",
        List(dealii::Patterns::Selection("ideal|none|both"), 0, big),
        "Feeding modes to sweep (Load/Feeding): ideal, none, both; the onset strain needs both.");
    prm.declare_entry("Strain rates",
                      "",
                      List(Double(0), 0, big),
                      "Strain rates to sweep (Load/Strain rate) in 1/s, each > 0.");
    prm.declare_entry(
        "Pressures", "", List(Double(), 0, big), "Pressures P_0 to sweep (Load/Pressure) in Pa.");
    prm.declare_entry(
        "Numbers of grains",
        "",
        List(Integer(1), 0, big),
        "Numbers of grains to sweep (Microstructure/Number of grains), each >= 1: the RVE-size "
        "study (the box grows with the number at fixed D_av).");
    prm.declare_entry(
        "Threads",
        "0",
        Integer(0),
        "Cases run at once, each on its own thread (0: the hardware concurrency). With more "
        "than one thread each case uses the KLU backend when Solver/Backend = automatic.");
    prm.declare_entry(
        "Report strains",
        "0.01, 0.02, 0.03, 0.04",
        List(Double(0), 0, big),
        "Tension: strains at which the stress stress_xx is reported (interpolated linearly "
        "in history.csv; absent for a case that did not reach the strain), each > 0.");
    prm.declare_entry(
        "Departure threshold",
        "0.1",
        Double(0),
        "Load/Feeding = both: the onset strain is the first strain where "
        "|stress_none - stress_ideal| / |stress_ideal| exceeds this relative difference.");
    prm.declare_entry(
        "Departure measure",
        "relative",
        dealii::Patterns::Selection("relative|initial ratio"),
        "Load/Feeding = both, the difference d compared with the departure threshold: relative: "
        "d = |stress_none - stress_ideal| / |stress_ideal| (0 when it exceeds the threshold from "
        "the start: the no-flux side stiffens the RVE at once); initial ratio: d = |r / r_0 - 1| "
        "with r = stress_none / stress_ideal and r_0 its value at strain 0 (when the curves "
        "start to diverge).");
    prm.leave_subsection();
  }

  bool
  sweep_requested(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Sweep");
    bool any = false;
    for (const char *entry : { "Solid fractions",
                               "Seeds",
                               "Feeding modes",
                               "Strain rates",
                               "Pressures",
                               "Numbers of grains" })
      any = any || !trim(prm.get(entry)).empty();
    prm.leave_subsection();
    return any;
  }

  int
  run_sweep(dealii::ParameterHandler &prm,
            const CommandLine &command_line,
            const SingleRun &run_case)
  {
    const auto start          = std::chrono::steady_clock::now();
    const std::string &origin = command_line.scene_file;
    Sweep sweep               = parse_sweep(prm, origin);
    const std::string root    = prm.get("Output directory");
    if (root.empty())
      throw SceneError("Scene '" + origin + "': Output directory is empty; name a directory.");
    prm.enter_subsection("Solver");
    const std::string backend = prm.get("Backend");
    prm.leave_subsection();

    std::size_t n_cases = 1;
    for (const Axis &axis : sweep.axes)
      n_cases *= axis.values.size();
    unsigned n_threads = static_cast<unsigned>(std::min<std::size_t>(sweep.n_threads, n_cases));
    std::string solver_note;
    if (n_threads > 1 && backend == "mumps")
    {
      // MPI is asked for MPI_THREAD_MULTIPLE, but what it provides is not
      // checked; MUMPS instances on several threads are not risked.
      solver_note = "Solver/Backend = mumps: the cases run one at a time";
      n_threads   = 1;
    }
    const bool force_klu = n_threads > 1 && backend == "automatic";
    if (force_klu)
      solver_note = "Solver/Backend = automatic: each case uses KLU (one factorization per thread)";
    const std::vector<Case> cases = make_cases(sweep, command_line, root, force_klu);

    // Every case is checked before anything is written.
    for (const Case &c : cases)
    {
      dealii::ParameterHandler case_prm;
      declare_rve_parameters(case_prm);
      read_scene(case_prm, c.command_line);
      try
      {
        const RveScene scene = parse_rve_scene(case_prm, origin);
        make_nuclei(scene);
      }
      catch (const std::exception &e)
      {
        throw SceneError("Sweep " + c.directory + " (" + c.label + "): " + deal_ii_message(e));
      }
    }
    std::cout << "hottear " << command_line.command << ": scene " << origin
              << "\n*** Sweep: " << cases.size() << " cases (";
    const char *separator = "";
    for (const Axis &axis : sweep.axes)
      if (axis.swept)
      {
        std::cout << separator << axis.sweep_entry << ": " << axis.values.size();
        separator = ", ";
      }
    std::cout << ") on " << n_threads << " thread(s)"
              << (solver_note.empty() ? "" : "; " + solver_note) << "\n";
    if (command_line.validate)
    {
      std::cout << "hottear " << command_line.command << ": scene '" << origin
                << "' is valid (a sweep of " << cases.size() << " cases).\n";
      return 0;
    }

    OutputDirectory output(root);
    std::vector<CaseResult> results(cases.size());
    {
      RouteCout route;
      std::atomic<std::size_t> next{ 0 };
      std::atomic<unsigned> n_done{ 0 };
      const auto worker = [&]()
      {
        for (std::size_t k = next++; k < cases.size(); k = next++)
        {
          const Case &c      = cases[k];
          CaseResult &r      = results[k];
          const auto begin   = std::chrono::steady_clock::now();
          RoutedBuffer::sink = &r.log;
          try
          {
            dealii::ParameterHandler case_prm;
            declare_rve_parameters(case_prm);
            read_scene(case_prm, c.command_line);
            const int code = run_case(case_prm, c.command_line, origin + " (" + c.directory + ")");
            if (code != 0)
              throw std::runtime_error("exit code " + std::to_string(code));
            collect(sweep, c.command_line.output_directory, r);
            r.ok = true;
          }
          catch (const std::exception &e)
          {
            r.error = deal_ii_message(e);
            r.log += "error: " + r.error + "\n";
          }
          RoutedBuffer::sink = nullptr;
          r.seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
          std::ostringstream line;
          line.precision(3);
          line << "    [" << ++n_done << "/" << cases.size() << "] " << c.directory << " ("
               << c.label << "): " << (r.ok ? "done" : "FAILED: " + r.error) << " in " << r.seconds
               << " s\n";
          route.say(line.str());
        }
      };
      std::vector<std::thread> pool;
      for (unsigned t = 1; t < n_threads; ++t)
        pool.emplace_back(worker);
      worker();
      for (std::thread &t : pool)
        t.join();
    }
    for (const Case &c : cases)
    {
      micro::AtomicFile log(output.file(c.directory + "/log.txt"));
      log.stream() << results[c.index].log;
      log.commit();
    }
    write_tables(sweep, cases, results, output);
    {
      micro::AtomicFile used(output.file("parameters_used.prm"));
      used.stream() << "# Parameters used by hottear " << command_line.command << " (sweep, scene "
                    << origin << ")\n"
                    << parameters_as_prm(prm);
      used.commit();
    }
    output.commit();
    unsigned n_failed = 0;
    for (const CaseResult &r : results)
      n_failed += r.ok ? 0 : 1;
    std::cout << "*** Output in " << output.path() << ": case_NNN/ (" << cases.size()
              << " cases, each with its log.txt), sweep_cases.csv, sweep_summary.csv, "
                 "sweep_summary.json, "
                 "sweep_*.svg, parameters_used.prm\n";
    std::cout << "    " << cases.size() - n_failed << " cases done, " << n_failed << " failed, "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
              << " s\n";
    if (n_failed > 0)
      std::cerr << "hottear " << command_line.command << ": " << n_failed
                << " sweep case(s) failed; see the status column of " << output.path()
                << "/sweep_cases.csv.\n";
    return n_failed > 0 ? 1 : 0;
  }
} // namespace hottear::coupling
