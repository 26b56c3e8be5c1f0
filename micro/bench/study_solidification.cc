// Study: permeability, percolation and RVE-size dependence of cooled RVEs
// (issue 4, "Measured and reported"; docs/rve-solidification-study.md).
//
//   study_solidification [all] [--csv DIR] [--seeds S]
//   study_solidification path     K, clusters and isolated liquid against gs, 200 grains,
//   seeds 1..S study_solidification films    Scheil against back-diffusion, seed 1: K and film
//   widths study_solidification steps    sensitivity to the driver's temperature step, seed 1
//   study_solidification size [--sizes N,N,...] [--size-seeds S,S,...]
//                                 the same quantities against the number of grains
//                                 (paths written from gs = 0.97 on)
//   study_solidification timing [--repeat R]
//                                 cooling a 200-grain RVE from the liquidus to gs = 0.98
//
// Every RVE: random hard-core nuclei (RandomNucleiParameters defaults: D_av =
// 100 um, separation 0.3 D_av), box, Al-Cu defaults (AlloyParameters,
// CoalescenceParameters), back-diffusion unless stated, cooled from the
// liquidus at -1 K/s in 1 K steps by cool_to_solid_fraction. Permeability:
// compute_permeability with the RVE's solid_state() and bridged() (grains
// fixed, MechanicsParameters defaults: mu = 1.5e-3 Pa s, no pipes). Tables
// are Markdown rows for the study page, each part preceded by the load
// average; --csv writes the raw data (DIR/study_*.csv) the plots are drawn
// from (micro/bench/results/study_plots.py). Build in Release.

#include <micro/base/box.h>
#include <micro/coalescence/coalescence.h>
#include <micro/mechanics/load_cases.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace hottear::micro;
  using Clock = std::chrono::steady_clock;

  const double nan         = std::numeric_limits<double>::quiet_NaN();
  const double D_av        = 100e-6;
  const double last_target = 1 - 1e-9; // cool to the eutectic without locating a target in its jump

  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  void
  print_load(const std::string &what)
  {
    std::ifstream in("/proc/loadavg");
    std::string line;
    std::getline(in, line);
    std::cout << "\n`cat /proc/loadavg` (" << what << "): " << line << "\n\n" << std::flush;
  }

  double
  median(std::vector<double> v)
  {
    if (v.empty())
      return nan;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }

  /** Two-sided 95 % Student t quantile for @p dof degrees of freedom. */
  double
  student_t95(const unsigned dof)
  {
    static const double t[] = { nan,   12.706, 4.303, 3.182, 2.776, 2.571, 2.447,
                                2.365, 2.306,  2.262, 2.228, 2.201, 2.179, 2.160,
                                2.145, 2.131,  2.120, 2.110, 2.101, 2.093, 2.086 };
    return dof < sizeof(t) / sizeof(t[0]) ? t[dof] : 1.96 + 2.4 / dof;
  }

  struct Stats
  {
    unsigned n  = 0;
    double mean = nan, sd = nan, ci = nan, min = nan, max = nan;
  };

  /** Mean, standard deviation, 95 % CI half-width (Student t) of the finite values. */
  Stats
  stats(const std::vector<double> &values)
  {
    Stats s;
    std::vector<double> v;
    for (const double x : values)
      if (std::isfinite(x))
        v.push_back(x);
    s.n = static_cast<unsigned>(v.size());
    if (v.empty())
      return s;
    s.mean = 0;
    for (const double x : v)
      s.mean += x / v.size();
    s.min = *std::min_element(v.begin(), v.end());
    s.max = *std::max_element(v.begin(), v.end());
    if (v.size() > 1)
    {
      double ss = 0;
      for (const double x : v)
        ss += (x - s.mean) * (x - s.mean);
      s.sd = std::sqrt(ss / (v.size() - 1));
      s.ci = student_t95(s.n - 1) * s.sd / std::sqrt(double(s.n));
    }
    return s;
  }

  std::string
  fmt(const double x, const char *f = "%.4f")
  {
    if (!std::isfinite(x))
      return "—";
    char b[64];
    std::snprintf(b, sizeof b, f, x);
    return b;
  }

  /** "mean ± sd" (or the single value). */
  std::string
  pm(const Stats &s, const char *f = "%.4f")
  {
    if (s.n == 0)
      return "—";
    if (s.n == 1 || !std::isfinite(s.sd))
      return fmt(s.mean, f);
    return fmt(s.mean, f) + " ± " + fmt(s.sd, f);
  }

  double
  kozeny_carman(const double gs)
  {
    return D_av * D_av * std::pow(1 - gs, 3) / (180 * gs * gs);
  }

  /** Hexagonal spacing with the grain area of D_av: s^2 sqrt3 / 2 = pi D_av^2 / 4. */
  double
  hexagonal_spacing()
  {
    return D_av * std::sqrt(M_PI / (2 * std::sqrt(3.)));
  }

  Topology
  random_rve(const unsigned n_grains, const std::uint64_t seed)
  {
    RandomNucleiParameters p;
    p.n_grains            = n_grains;
    p.mean_grain_diameter = D_av;
    p.seed                = seed;
    return tessellate(generate_random_nuclei(p), BoundaryKind::box);
  }

  RveSolidificationParameters
  parameters(const SolidificationModel model)
  {
    RveSolidificationParameters p;
    p.model = model;
    return p;
  }

  /** One recorded cooling step. */
  struct Record
  {
    double time = 0, T = 0, gs = 0;
    bool eutectic      = false;
    unsigned n_bridges = 0, n_clusters = 0, n_liquid = 0;
    unsigned bridges_attractive = 0, bridges_repulsive = 0, held = 0;
    double largest = 0, iso_all = 0, iso_top = 0;
    /** The liquid (channels and boundary films) connects the left and right / bottom and top sides.
     */
    bool span_x = true, span_y = true;
    /** A rigid cluster connects the left and right / bottom and top sides (the tension test locks).
     */
    bool solid_x = false, solid_y = false;
    /** K with the grains fixed; exactly 0 where the liquid does not span the RVE in that direction.
     */
    double Kxx = nan, Kyy = nan, K_seconds = 0;
  };

  struct Counters
  {
    unsigned permeability_failures = 0;
    std::string first_failure;
    double max_backward_error = 0, max_mass_imbalance = 0, max_K_mismatch = 0;
    /** Largest |K| returned where the liquid does not span (round-off), relative to K_hex(0.8). */
    double max_K_not_spanning = 0;
    unsigned n_not_spanning   = 0;
  } counters;

  /**
   * Whether the liquid connects the two sides of @p direction (0: left-right,
   * 1: bottom-top): the graph of vertices joined by liquid channels and by
   * boundary films that are not fully solid (the conductances the
   * permeability solve sees).
   */
  bool
  spans(const RveSolidification &rve, const unsigned direction)
  {
    const Topology &t = rve.network();
    std::vector<std::vector<unsigned>> adjacent(t.n_vertices());
    for (unsigned c = 0; c < t.n_channels(); ++c)
      if (!rve.bridged()[c])
      {
        adjacent[t.channels[c].vertices[0]].push_back(t.channels[c].vertices[1]);
        adjacent[t.channels[c].vertices[1]].push_back(t.channels[c].vertices[0]);
      }
    for (unsigned f = 0; f < t.n_boundary_faces(); ++f)
      if (rve.solid_state().face_solid_fraction[f] < 1)
      {
        adjacent[t.boundary_faces[f].vertices[0]].push_back(t.boundary_faces[f].vertices[1]);
        adjacent[t.boundary_faces[f].vertices[1]].push_back(t.boundary_faces[f].vertices[0]);
      }
    const unsigned inlet  = side_bit(direction == 0 ? Side::left : Side::bottom);
    const unsigned outlet = side_bit(direction == 0 ? Side::right : Side::top);
    std::vector<char> seen(t.n_vertices(), 0);
    std::vector<unsigned> stack;
    for (unsigned v = 0; v < t.n_vertices(); ++v)
      if ((t.vertices[v].sides & inlet) && !adjacent[v].empty())
      {
        seen[v] = 1;
        stack.push_back(v);
      }
    while (!stack.empty())
    {
      const unsigned v = stack.back();
      stack.pop_back();
      if (t.vertices[v].sides & outlet)
        return true;
      for (const unsigned w : adjacent[v])
        if (!seen[w])
        {
          seen[w] = 1;
          stack.push_back(w);
        }
    }
    return false;
  }

  /** The permeability of the RVE's current state (NaN and counted if the library throws). */
  std::pair<double, double>
  permeability(const RveSolidification &rve, double *seconds = nullptr)
  {
    const auto t0 = Clock::now();
    try
    {
      const PermeabilityResult K = compute_permeability(rve.network(),
                                                        rve.solid_state(),
                                                        MechanicsParameters(),
                                                        1.0,
                                                        { { true, true } },
                                                        rve.bridged());
      if (seconds)
        *seconds = seconds_since(t0);
      counters.max_backward_error = std::max(counters.max_backward_error, K.backward_error);
      counters.max_mass_imbalance = std::max(counters.max_mass_imbalance, K.mass_imbalance);
      std::array<double, 2> out;
      for (unsigned d = 0; d < 2; ++d)
      {
        out[d] = K.K(d, d);
        if (spans(rve, d))
          counters.max_K_mismatch = std::max(
              counters.max_K_mismatch, std::abs(K.K_from_boundary_flux[d] - K.K(d, d)) / K.K(d, d));
        else
        {
          ++counters.n_not_spanning;
          counters.max_K_not_spanning =
              std::max(counters.max_K_not_spanning,
                       std::abs(out[d]) / hexagonal_permeability(hexagonal_spacing(), 0.8));
          out[d] = 0;
        }
      }
      return { out[0], out[1] };
    }
    catch (const std::exception &e)
    {
      if (seconds)
        *seconds = seconds_since(t0);
      if (counters.permeability_failures++ == 0)
      {
        std::ostringstream m;
        m << "gs " << rve.solid_fraction() << ", T " << rve.temperature() << " K, "
          << rve.network().n_grains() << " grains: " << e.what();
        counters.first_failure = m.str();
      }
      return { nan, nan };
    }
  }

  /** Whether one cluster of bridged grains touches both sides of direction 0 (left-right) and 1
   * (bottom-top). */
  std::array<bool, 2>
  solid_spans(const Topology &t, const std::vector<char> &bridged)
  {
    std::vector<unsigned> parent(t.n_grains());
    for (unsigned g = 0; g < t.n_grains(); ++g)
      parent[g] = g;
    const std::function<unsigned(unsigned)> find = [&](unsigned g)
    {
      while (parent[g] != g)
        g = parent[g] = parent[parent[g]];
      return g;
    };
    for (unsigned c = 0; c < t.n_channels(); ++c)
      if (bridged[c])
        parent[find(t.channels[c].grains[0])] = find(t.channels[c].grains[1]);
    std::vector<unsigned> sides(t.n_grains(), 0);
    for (const BoundaryFace &f : t.boundary_faces)
      sides[find(f.grain)] |= side_bit(f.side);
    std::array<bool, 2> out = { { false, false } };
    for (const unsigned m : sides)
    {
      out[0] = out[0] || ((m & side_bit(Side::left)) && (m & side_bit(Side::right)));
      out[1] = out[1] || ((m & side_bit(Side::bottom)) && (m & side_bit(Side::top)));
    }
    return out;
  }

  /** Per channel: attractive boundary. */
  std::vector<char>
  attractive_channels(const Topology &topology, const CoalescenceParameters &p)
  {
    std::vector<char> a(topology.n_channels());
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      a[c] =
          is_attractive(misorientation(topology.grains[topology.channels[c].grains[0]].orientation,
                                       topology.grains[topology.channels[c].grains[1]].orientation),
                        p);
    return a;
  }

  Record
  make_record(const RveSolidification &rve,
              const SolidificationRecord &r,
              const std::vector<char> &attractive)
  {
    Record out;
    out.time       = r.time;
    out.T          = r.temperature;
    out.gs         = r.solid_fraction;
    out.eutectic   = rve.eutectic_reached();
    out.n_bridges  = r.n_bridges;
    out.n_clusters = r.percolation.n_clusters;
    out.n_liquid   = r.percolation.n_liquid_channels;
    out.largest    = r.percolation.largest_cluster_fraction;
    out.iso_all    = r.percolation.isolated_channel_fraction;
    out.iso_top    = percolation_statistics(rve.network(), rve.bridged(), side_bit(Side::top))
                      .isolated_channel_fraction;
    out.span_x                   = spans(rve, 0);
    out.span_y                   = spans(rve, 1);
    const std::array<bool, 2> sp = solid_spans(rve.network(), rve.bridged());
    out.solid_x                  = sp[0];
    out.solid_y                  = sp[1];
    for (unsigned c = 0; c < rve.network().n_channels(); ++c)
    {
      if (rve.bridged()[c])
        ++(attractive[c] ? out.bridges_attractive : out.bridges_repulsive);
      else if (!std::isnan(rve.closure_temperature()[c]))
        ++out.held;
    }
    return out;
  }

  /**
   * Cools @p rve in stages to each of @p targets (the last one: the
   * eutectic), recording every step; @p permeability_from: compute K at
   * every record with gs at or above it (> 1: never); K is computed at
   * every stage end anyway. Returns the records without duplicates.
   */
  std::vector<Record>
  cool(RveSolidification &rve,
       const std::vector<double> &targets,
       const double permeability_from,
       const double temperature_step                = 1,
       std::vector<CoolingResult> *results          = nullptr,
       const std::function<void(double)> &at_target = {})
  {
    const std::vector<char> attractive =
        attractive_channels(rve.network(), rve.parameters().coalescence);
    std::vector<Record> records;
    for (const double target : targets)
    {
      CoolingParameters cooling;
      cooling.cooling_rate          = -1;
      cooling.temperature_step      = temperature_step;
      cooling.target_solid_fraction = target;
      bool first                    = true;
      const CoolingResult r =
          cool_to_solid_fraction(rve,
                                 cooling,
                                 [&](SolidificationRecord &s)
                                 {
                                   const bool duplicate = first && !records.empty();
                                   first                = false;
                                   if (duplicate)
                                     return;
                                   Record rec = make_record(rve, s, attractive);
                                   if (!rec.eutectic && rec.gs >= permeability_from)
                                     std::tie(rec.Kxx, rec.Kyy) = permeability(rve, &rec.K_seconds);
                                   records.push_back(rec);
                                 });
      if (results)
        results->push_back(r);
      if (rve.eutectic_reached())
        break;
      Record &last = records.back();
      if (std::isnan(last.Kxx))
        std::tie(last.Kxx, last.Kyy) = permeability(rve, &last.K_seconds);
      if (at_target)
        at_target(target);
    }
    return records;
  }

  /** The first gs at which @p fraction reaches 1 % (the library's interpolation), before the
   * eutectic. */
  double
  gs_at_one_percent(const std::vector<Record> &records, double Record::*fraction)
  {
    for (std::size_t k = 1; k < records.size(); ++k)
    {
      const Record &a = records[k - 1], &b = records[k];
      if (b.eutectic)
        break;
      const double fa = a.*fraction, fb = b.*fraction;
      if (fb >= 0.01)
        return fa >= 0.01 ? b.gs : a.gs + (0.01 - fa) / (fb - fa) * (b.gs - a.gs);
    }
    return nan;
  }

  /** The solid fraction of the first record (before the eutectic) where the liquid no longer spans
   * along @p d. */
  double
  gs_no_span(const std::vector<Record> &records, const unsigned d)
  {
    for (const Record &r : records)
      if (!r.eutectic && !(d == 0 ? r.span_x : r.span_y))
        return r.gs;
    return nan;
  }

  /** The solid fraction of the first record (before the eutectic) where a cluster spans along @p d.
   */
  double
  gs_solid_span(const std::vector<Record> &records, const unsigned d)
  {
    for (const Record &r : records)
      if (!r.eutectic && (d == 0 ? r.solid_x : r.solid_y))
        return r.gs;
    return nan;
  }

  /** The last record before the eutectic. */
  const Record &
  last_before_eutectic(const std::vector<Record> &records)
  {
    for (std::size_t k = records.size(); k-- > 0;)
      if (!records[k].eutectic)
        return records[k];
    return records.front();
  }

  /** The record at (the stage end) gs = @p target, or null. */
  const Record *
  at(const std::vector<Record> &records, const double target)
  {
    for (const Record &r : records)
      if (!r.eutectic && std::abs(r.gs - target) <= 1e-6)
        return &r;
    return nullptr;
  }

  double
  max_before_eutectic(const std::vector<Record> &records, double Record::*field)
  {
    double m = 0;
    for (const Record &r : records)
      if (!r.eutectic)
        m = std::max(m, r.*field);
    return m;
  }

  /** @p field interpolated at @p gs from the pre-eutectic records (log-linear for @p log when both
   * ends > 0). */
  double
  interpolate(const std::vector<Record> &records,
              const double gs,
              const std::function<double(const Record &)> &field,
              const bool log)
  {
    for (std::size_t k = 1; k < records.size(); ++k)
    {
      const Record &a = records[k - 1], &b = records[k];
      if (b.eutectic)
        break;
      if (a.gs <= gs && gs <= b.gs)
      {
        const double fa = field(a), fb = field(b);
        const double s = b.gs > a.gs ? (gs - a.gs) / (b.gs - a.gs) : 1;
        if (log && fa > 0 && fb > 0)
          return std::exp(std::log(fa) + s * (std::log(fb) - std::log(fa)));
        return fa + s * (fb - fa);
      }
    }
    return nan;
  }

  void
  write_records(std::ofstream &out,
                const std::string &prefix,
                const std::vector<Record> &records,
                const double from = 0)
  {
    out.precision(10);
    for (const Record &r : records)
      if (r.gs >= from)
        out << prefix << ',' << r.time << ',' << r.T << ',' << r.gs << ',' << int(r.eutectic) << ','
            << r.n_bridges << ',' << r.bridges_attractive << ',' << r.bridges_repulsive << ','
            << r.held << ',' << r.n_clusters << ',' << r.largest << ',' << r.n_liquid << ','
            << r.iso_all << ',' << r.iso_top << ',' << int(r.span_x) << ',' << int(r.span_y) << ','
            << int(r.solid_x) << ',' << int(r.solid_y) << ',' << r.Kxx << ',' << r.Kyy << '\n';
  }

  const char *record_header = "time_s,temperature_K,solid_fraction,eutectic,n_bridges,bridges_"
                              "attractive,bridges_repulsive,held_films,"
                              "n_clusters,largest_cluster_fraction,n_liquid_channels,isolated_all_"
                              "sides,isolated_top,spans_x,spans_y,cluster_spans_x,"
                              "cluster_spans_y,K_xx_m2,K_yy_m2";

  struct Options
  {
    std::string csv;
    unsigned seeds = 8, repeat = 5;
    std::vector<unsigned> sizes      = { 100, 200, 300, 1000, 3000, 10000 };
    std::vector<unsigned> size_seeds = { 16, 16, 16, 8, 8, 6 };
  };

  std::ofstream
  csv_file(const Options &o, const std::string &name)
  {
    std::ofstream f;
    if (!o.csv.empty())
    {
      f.open(o.csv + "/" + name);
      if (!f)
        throw std::runtime_error("cannot write " + o.csv + "/" + name);
    }
    return f;
  }

  // ------------------------------------------------------------------ path
  void
  run_path(const Options &o)
  {
    print_load("path, before");
    const auto t0           = Clock::now();
    const unsigned n_grains = 200;
    std::vector<std::vector<Record>> runs;
    std::vector<double> gs_1pct_library;
    std::ofstream raw = csv_file(o, "study_path.csv");
    if (raw)
      raw << "model,seed," << record_header << '\n';
    for (unsigned seed = 1; seed <= o.seeds; ++seed)
    {
      const Topology topology = random_rve(n_grains, seed);
      RveSolidification rve(topology, parameters(SolidificationModel::back_diffusion));
      std::vector<CoolingResult> results;
      runs.push_back(cool(rve, { last_target }, 0.78, 1, &results));
      gs_1pct_library.push_back(results.front().gs_1pct_isolated);
      if (raw)
        write_records(raw, "back-diffusion," + std::to_string(seed), runs.back());
    }
    std::vector<std::vector<Record>> scheil_runs;
    for (unsigned seed = 1; seed <= o.seeds; ++seed)
    {
      const Topology topology = random_rve(n_grains, seed);
      RveSolidification rve(topology, parameters(SolidificationModel::scheil));
      scheil_runs.push_back(cool(rve, { last_target }, 0.78));
      if (raw)
        write_records(raw, "scheil," + std::to_string(seed), scheil_runs.back());
    }
    const double path_seconds = seconds_since(t0);

    // Per seed.
    std::ostringstream perc, bridges;
    perc << "### Percolation per seed (200 grains, back-diffusion, 1 K steps)\n\n"
            "| seed | gs before eutectic (T K) | gs_1pct all sides | gs_1pct top | max isolated "
            "all / top | no liquid "
            "path x / y at gs | a cluster spans x / y at gs |\n|---|---|---|---|---|---|---|\n";
    bridges << "### Bridges per seed (attractive / repulsive; held = repulsive films at d/2 "
               "waiting for Delta T_b)\n\n"
               "| seed | channels | attractive | bridges at 0.98 (held) | bridges at 0.995 (held) "
               "| bridges before "
               "eutectic | largest cluster at 0.98 / 0.995 / before eutectic "
               "|\n|---|---|---|---|---|---|---|\n";
    std::vector<double> g1_all, g1_top, gmax, iso_max_all, iso_max_top, nospan_x, nospan_y, solid_x,
        solid_y, dTb_mean, attractive_share;
    double dTb_max      = 0;
    const auto first_at = [](const std::vector<Record> &r, const double g) -> const Record *
    {
      for (const Record &x : r)
        if (x.gs >= g && !x.eutectic)
          return &x;
      return nullptr;
    };
    const auto bridge_text = [](const Record *x)
    {
      return x ? std::to_string(x->bridges_attractive) + " / " +
                     std::to_string(x->bridges_repulsive) + " (" + std::to_string(x->held) + ")"
               : std::string("—");
    };
    for (unsigned s = 0; s < runs.size(); ++s)
    {
      const std::vector<Record> &r = runs[s];
      const Topology topology      = random_rve(n_grains, s + 1);
      const auto attractive        = attractive_channels(topology, CoalescenceParameters());
      const unsigned n_attractive  = std::count(attractive.begin(), attractive.end(), 1);
      const Record &last           = last_before_eutectic(r);
      const double a               = gs_at_one_percent(r, &Record::iso_all),
                   t               = gs_at_one_percent(r, &Record::iso_top);
      if (!(std::isnan(a) && std::isnan(gs_1pct_library[s])) &&
          std::abs(a - gs_1pct_library[s]) > 1e-12)
        std::cout << "(seed " << s + 1 << ": gs_1pct from the records " << a
                  << " differs from the library's " << gs_1pct_library[s] << ")\n";
      g1_all.push_back(a);
      g1_top.push_back(t);
      gmax.push_back(last.gs);
      iso_max_all.push_back(max_before_eutectic(r, &Record::iso_all));
      iso_max_top.push_back(max_before_eutectic(r, &Record::iso_top));
      nospan_x.push_back(gs_no_span(r, 0));
      nospan_y.push_back(gs_no_span(r, 1));
      solid_x.push_back(gs_solid_span(r, 0));
      solid_y.push_back(gs_solid_span(r, 1));
      const Record *r98 = first_at(r, 0.98), *r995 = first_at(r, 0.995);
      perc << "| " << s + 1 << " | " << fmt(last.gs) << " (" << fmt(last.T, "%.1f") << ") | "
           << fmt(a) << " | " << fmt(t) << " | " << fmt(100 * iso_max_all.back(), "%.1f") << " % / "
           << fmt(100 * iso_max_top.back(), "%.1f") << " % | " << fmt(nospan_x.back()) << " / "
           << fmt(nospan_y.back()) << " | " << fmt(solid_x.back()) << " / " << fmt(solid_y.back())
           << " |\n";
      bridges << "| " << s + 1 << " | " << topology.n_channels() << " | " << n_attractive << " ("
              << fmt(100. * n_attractive / topology.n_channels(), "%.0f") << " %) | "
              << bridge_text(r98) << " | " << bridge_text(r995) << " | " << bridge_text(&last)
              << " | "
              << fmt(interpolate(
                         r, 0.98, [](const Record &x) { return x.largest; }, false),
                     "%.3f")
              << " / "
              << fmt(interpolate(
                         r, 0.995, [](const Record &x) { return x.largest; }, false),
                     "%.3f")
              << " / " << fmt(last.largest, "%.3f") << " |\n";
      std::vector<double> dTb;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!attractive[c])
          dTb.push_back(bridging_undercooling(
              misorientation(topology.grains[topology.channels[c].grains[0]].orientation,
                             topology.grains[topology.channels[c].grains[1]].orientation),
              CoalescenceParameters()));
      const Stats sd = stats(dTb);
      dTb_mean.push_back(sd.mean);
      dTb_max = std::max(dTb_max, sd.max);
      attractive_share.push_back(double(n_attractive) / topology.n_channels());
    }
    const Stats s_all = stats(g1_all), s_top = stats(g1_top);
    perc << "| mean ± sd [CI95] | " << pm(stats(gmax)) << " | " << pm(s_all) << " ["
         << fmt(s_all.ci) << "] | " << pm(s_top) << " [" << fmt(s_top.ci) << "] | "
         << fmt(100 * stats(iso_max_all).mean, "%.1f") << " % / "
         << fmt(100 * stats(iso_max_top).mean, "%.1f") << " % | " << pm(stats(nospan_x)) << " / "
         << pm(stats(nospan_y)) << " | " << pm(stats(solid_x)) << " / " << pm(stats(solid_y))
         << " |\n";
    std::cout << perc.str() << "\n"
              << bridges.str() << "\ngs_1pct isolated reached by " << s_all.n << " (all sides) and "
              << s_top.n << " (top) of " << runs.size() << " seeds; attractive channels "
              << pm(stats(attractive_share), "%.3f") << "; Delta T_b of the repulsive ones: mean "
              << pm(stats(dTb_mean), "%.3f") << " K, max " << fmt(dTb_max, "%.3f") << " K\n\n";

    // Statistics on a common gs grid.
    const double gs_end = stats(gmax).min;
    std::vector<double> grid;
    for (int i = 0; 0.80 + 0.0025 * i <= 0.97 + 1e-12; ++i)
      grid.push_back(0.80 + 0.0025 * i);
    for (int i = 1; 0.97 + 0.0005 * i <= gs_end + 1e-12; ++i)
      grid.push_back(0.97 + 0.0005 * i);
    if (grid.back() < gs_end - 1e-6)
      grid.push_back(gs_end);
    std::ofstream st = csv_file(o, "study_path_stats.csv");
    if (st)
    {
      st.precision(8);
      st << "solid_fraction,n_seeds";
      for (const char *q : { "K_xx",
                             "K_yy",
                             "n_clusters",
                             "largest_cluster",
                             "isolated_all",
                             "isolated_top",
                             "bridges" })
        st << ',' << q << "_mean," << q << "_sd," << q << "_ci95," << q << "_min," << q << "_max";
      st << ",K_kozeny_carman,K_hexagonal,K_xx_scheil_mean,K_xx_scheil_sd,K_xx_bd_over_scheil_mean,"
            "K_xx_bd_over_scheil_sd\n";
    }
    const std::vector<std::pair<const char *, std::function<double(const Record &)>>> fields = {
      { "K_xx", [](const Record &r) { return r.Kxx; } },
      { "K_yy", [](const Record &r) { return r.Kyy; } },
      { "n_clusters", [](const Record &r) { return double(r.n_clusters); } },
      { "largest_cluster", [](const Record &r) { return r.largest; } },
      { "isolated_all", [](const Record &r) { return r.iso_all; } },
      { "isolated_top", [](const Record &r) { return r.iso_top; } },
      { "bridges", [](const Record &r) { return double(r.n_bridges); } },
    };
    std::cout << "### Against gs (200 grains, seeds 1-" << o.seeds
              << ", back-diffusion; mean ± sd over seeds, 95 % CI half-width in brackets)\n\n"
                 "| gs | K_xx (m²) | K_yy (m²) | K_KC (m²) | K_hex (m²) | K_xx / K_hex | clusters "
                 "| largest cluster | "
                 "isolated, all sides | isolated, top only | K_xx back-diffusion / Scheil "
                 "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    const double s_hex = hexagonal_spacing();
    for (const double g : grid)
    {
      std::vector<Stats> row;
      for (const auto &[name, f] : fields)
      {
        std::vector<double> v;
        for (const auto &r : runs)
          v.push_back(interpolate(r, g, f, name[0] == 'K'));
        row.push_back(stats(v));
      }
      const double kc = kozeny_carman(g), kh = hexagonal_permeability(s_hex, g);
      std::vector<double> k_scheil, ratio;
      for (std::size_t k = 0; k < scheil_runs.size(); ++k)
      {
        const auto Kxx = [](const Record &r) { return r.Kxx; };
        k_scheil.push_back(interpolate(scheil_runs[k], g, Kxx, true));
        ratio.push_back(k_scheil.back() > 0 ? interpolate(runs[k], g, Kxx, true) / k_scheil.back()
                                            : nan);
      }
      const Stats s_scheil = stats(k_scheil), s_ratio = stats(ratio);
      if (st)
      {
        st << g << ',' << row[0].n;
        for (const Stats &s : row)
          st << ',' << s.mean << ',' << s.sd << ',' << s.ci << ',' << s.min << ',' << s.max;
        st << ',' << kc << ',' << kh << ',' << s_scheil.mean << ',' << s_scheil.sd << ','
           << s_ratio.mean << ',' << s_ratio.sd << '\n';
      }
      const long i = std::lround(g * 1e4);
      if ((i % 200 == 0 && i <= 9400) || i == 9500 || i == 9600 || i == 9700 || i == 9750 ||
          i == 9800 || i == 9850 || i == 9900 || i == 9925 || i == 9950 || i == 9970 || i == 9980 ||
          i == 9990 || g == grid.back())
        std::cout << "| " << fmt(g, "%.4f") << " | " << pm(row[0], "%.3g") << " ["
                  << fmt(row[0].ci, "%.2g") << "] | " << pm(row[1], "%.3g") << " ["
                  << fmt(row[1].ci, "%.2g") << "] | " << fmt(kc, "%.3g") << " | " << fmt(kh, "%.3g")
                  << " | " << fmt(row[0].mean / kh, "%.2f") << " | " << pm(row[2], "%.1f") << " | "
                  << pm(row[3], "%.3f") << " | " << pm(row[4], "%.4f") << " | "
                  << pm(row[5], "%.4f") << " | " << pm(s_ratio, "%.3f") << " |\n";
    }
    double K_seconds = 0;
    unsigned n_K     = 0;
    for (const auto &r : runs)
      for (const Record &x : r)
        if (x.K_seconds > 0)
        {
          K_seconds += x.K_seconds;
          ++n_K;
        }
    std::cout << "\npath part: " << fmt(path_seconds, "%.1f") << " s wall (" << 2 * o.seeds
              << " cooled RVEs to the eutectic, " << n_K << " permeability computations, "
              << fmt(1e3 * K_seconds / std::max(1u, n_K), "%.1f") << " ms each)\n";
    print_load("path, after");
  }

  // ----------------------------------------------------------------- films
  void
  run_films(const Options &o)
  {
    print_load("films, before");
    const Topology topology = random_rve(200, 1);
    std::ofstream out       = csv_file(o, "study_films.csv");
    if (out)
      out << "model,target_solid_fraction,channel,H_um,L_tot_um,g,h_um,bridged,attractive\n";
    const auto attractive = attractive_channels(topology, CoalescenceParameters());
    std::cout
        << "### Scheil against back-diffusion, seed 1 (200 grains, " << topology.n_channels()
        << " channels): film half-widths h = H(1 - sqrt g) of all channels (bridged: h = 0)\n\n"
           "| model | gs | T (K) | K_xx (m²) | K_yy (m²) | h P10 / P50 / P90 (µm) | P90 / P10 | CV "
           "of h | "
           "bridged | corr(H, g) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto model : { SolidificationModel::scheil, SolidificationModel::back_diffusion })
    {
      const char *name = model == SolidificationModel::scheil ? "scheil" : "back-diffusion";
      RveSolidification rve(topology, parameters(model));
      cool(rve,
           { 0.90, 0.95, 0.98 },
           2,
           1,
           nullptr,
           [&](const double target)
           {
             const auto [Kxx, Kyy] = permeability(rve);
             std::vector<double> h, H, g;
             unsigned n_bridged = 0;
             for (unsigned c = 0; c < topology.n_channels(); ++c)
             {
               const double gc = rve.solid_state().channel_solid_fraction[c];
               const double Hc = topology.channels[c].height;
               const double hc = rve.bridged()[c] ? 0. : Hc * (1 - std::sqrt(gc));
               n_bridged += rve.bridged()[c];
               h.push_back(hc);
               H.push_back(Hc);
               g.push_back(gc);
               if (out)
                 out << name << ',' << target << ',' << c << ',' << 1e6 * Hc << ','
                     << 1e6 * topology.channels[c].length << ',' << gc << ',' << 1e6 * hc << ','
                     << int(rve.bridged()[c]) << ',' << int(attractive[c]) << '\n';
             }
             std::vector<double> sorted = h;
             std::sort(sorted.begin(), sorted.end());
             const auto pct = [&](const double p)
             { return sorted[std::min<std::size_t>(sorted.size() - 1, p * sorted.size())]; };
             const Stats sh = stats(h);
             // Pearson correlation of H and g.
             const Stats sH = stats(H), sg = stats(g);
             double cov = 0;
             for (std::size_t k = 0; k < H.size(); ++k)
               cov += (H[k] - sH.mean) * (g[k] - sg.mean) / (H.size() - 1);
             const double corr = sg.sd > 0 ? cov / (sH.sd * sg.sd) : nan;
             std::cout << "| " << name << " | " << fmt(target, "%.2f") << " | "
                       << fmt(rve.temperature(), "%.1f") << " | " << fmt(Kxx, "%.3g") << " | "
                       << fmt(Kyy, "%.3g") << " | " << fmt(1e6 * pct(0.1), "%.3f") << " / "
                       << fmt(1e6 * pct(0.5), "%.3f") << " / " << fmt(1e6 * pct(0.9), "%.3f")
                       << " | " << fmt(pct(0.1) > 0 ? pct(0.9) / pct(0.1) : nan, "%.1f") << " | "
                       << fmt(sh.sd / sh.mean, "%.2f") << " | " << n_bridged << " | "
                       << fmt(corr, "%.2f") << " |\n";
           });
    }
    print_load("films, after");
  }

  // ----------------------------------------------------------------- steps
  void
  run_steps(const Options &o)
  {
    print_load("steps, before");
    const Topology topology = random_rve(200, 1);
    std::ofstream out       = csv_file(o, "study_steps.csv");
    if (out)
      out << "temperature_step_K,K_xx_090,K_xx_095,K_xx_098,gs_1pct_all,gs_1pct_top,bridges_098,"
             "largest_098,gs_before_"
             "eutectic,max_isolated_all,seconds\n";
    std::cout << "### The driver's temperature step (seed 1, 200 grains, back-diffusion)\n\n"
                 "| step (K) | K_xx at 0.90 | K_xx at 0.95 | K_xx at 0.98 | gs_1pct all / top | "
                 "bridges at 0.98 | "
                 "largest cluster at 0.98 | gs before eutectic | max isolated (all) | s |\n"
                 "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const double step : { 2., 1., 0.5, 0.25 })
    {
      const auto t0 = Clock::now();
      RveSolidification rve(topology, parameters(SolidificationModel::back_diffusion));
      const std::vector<Record> r = cool(rve, { 0.90, 0.95, 0.98, last_target }, 2, step);
      const double seconds        = seconds_since(t0);
      const Record *a = at(r, 0.90), *b = at(r, 0.95), *c = at(r, 0.98);
      const double g_all = gs_at_one_percent(r, &Record::iso_all),
                   g_top = gs_at_one_percent(r, &Record::iso_top);
      const Record &last = last_before_eutectic(r);
      std::cout << "| " << step << " | " << fmt(a->Kxx, "%.4g") << " | " << fmt(b->Kxx, "%.4g")
                << " | " << fmt(c->Kxx, "%.4g") << " | " << fmt(g_all) << " / " << fmt(g_top)
                << " | " << c->n_bridges << " | " << fmt(c->largest, "%.3f") << " | "
                << fmt(last.gs) << " | " << fmt(max_before_eutectic(r, &Record::iso_all), "%.4f")
                << " | " << fmt(seconds, "%.2f") << " |\n";
      if (out)
        out << step << ',' << a->Kxx << ',' << b->Kxx << ',' << c->Kxx << ',' << g_all << ','
            << g_top << ',' << c->n_bridges << ',' << c->largest << ',' << last.gs << ','
            << max_before_eutectic(r, &Record::iso_all) << ',' << seconds << '\n';
    }
    print_load("steps, after");
  }

  // ------------------------------------------------------------------ size
  void
  run_size(const Options &o)
  {
    print_load("size, before");
    const auto t_start                = Clock::now();
    std::ofstream out                 = csv_file(o, "study_size.csv");
    std::ofstream raw                 = csv_file(o, "study_size_paths.csv");
    const std::vector<double> targets = { 0.90, 0.95, 0.98, 0.995 };
    if (out)
    {
      out << "n_grains,seed,n_channels";
      for (const double t : targets)
        out << ",K_xx_" << std::lround(1000 * t) << ",K_yy_" << std::lround(1000 * t)
            << ",isolated_all_" << std::lround(1000 * t) << ",isolated_top_"
            << std::lround(1000 * t) << ",largest_" << std::lround(1000 * t) << ",clusters_"
            << std::lround(1000 * t);
      out << ",gs_1pct_all,gs_1pct_top,gs_no_liquid_path_x,gs_no_liquid_path_y,gs_cluster_spans_x,"
             "gs_cluster_spans_y,"
             "gs_before_eutectic,largest_before_eutectic,max_isolated_all,max_isolated_top,seconds,"
             "K_seconds\n";
    }
    if (raw)
      raw << "n_grains,seed," << record_header << '\n'; // records from gs = 0.97 on
    struct Row
    {
      unsigned n = 0, seeds = 0;
      std::vector<double> Kxx90, ratio90, Kxx95, Kxx98, Kxx995, g1all, g1top, iso995, largest995,
          clusters995, nolx, solx, gmax, seconds;
    };
    std::vector<Row> rows;
    for (std::size_t k = 0; k < o.sizes.size(); ++k)
    {
      Row row;
      row.n = o.sizes[k];
      for (unsigned seed = 1; seed <= (k < o.size_seeds.size() ? o.size_seeds[k] : 1); ++seed)
      {
        const auto t0           = Clock::now();
        const Topology topology = random_rve(row.n, seed);
        RveSolidification rve(topology, parameters(SolidificationModel::back_diffusion));
        std::vector<double> stages = targets;
        stages.push_back(last_target);
        const std::vector<Record> r = cool(rve, stages, 2);
        const double seconds        = seconds_since(t0);
        double K_seconds            = 0;
        for (const Record &x : r)
          K_seconds += x.K_seconds;
        std::vector<const Record *> a;
        for (const double t : targets)
          a.push_back(at(r, t));
        const Record &last = last_before_eutectic(r);
        const double g_all = gs_at_one_percent(r, &Record::iso_all),
                     g_top = gs_at_one_percent(r, &Record::iso_top);
        const auto get     = [&](const std::size_t i, double Record::*f)
        { return a[i] ? a[i]->*f : nan; };
        ++row.seeds;
        row.Kxx90.push_back(get(0, &Record::Kxx));
        row.ratio90.push_back(get(0, &Record::Kyy) / get(0, &Record::Kxx));
        row.Kxx95.push_back(get(1, &Record::Kxx));
        row.Kxx98.push_back(get(2, &Record::Kxx));
        row.Kxx995.push_back(get(3, &Record::Kxx));
        row.g1all.push_back(g_all);
        row.g1top.push_back(g_top);
        row.iso995.push_back(get(3, &Record::iso_all));
        row.largest995.push_back(get(3, &Record::largest));
        row.clusters995.push_back(a[3] ? double(a[3]->n_clusters) / row.n : nan);
        row.nolx.push_back(gs_no_span(r, 0));
        row.solx.push_back(gs_solid_span(r, 0));
        row.gmax.push_back(last.gs);
        row.seconds.push_back(seconds);
        if (out)
        {
          out.precision(10);
          out << row.n << ',' << seed << ',' << topology.n_channels();
          for (std::size_t i = 0; i < targets.size(); ++i)
            out << ',' << get(i, &Record::Kxx) << ',' << get(i, &Record::Kyy) << ','
                << get(i, &Record::iso_all) << ',' << get(i, &Record::iso_top) << ','
                << get(i, &Record::largest) << ',' << (a[i] ? double(a[i]->n_clusters) : nan);
          out << ',' << g_all << ',' << g_top << ',' << gs_no_span(r, 0) << ',' << gs_no_span(r, 1)
              << ',' << gs_solid_span(r, 0) << ',' << gs_solid_span(r, 1) << ',' << last.gs << ','
              << last.largest << ',' << max_before_eutectic(r, &Record::iso_all) << ','
              << max_before_eutectic(r, &Record::iso_top) << ',' << seconds << ',' << K_seconds
              << '\n'
              << std::flush;
        }
        if (raw)
          write_records(raw, std::to_string(row.n) + "," + std::to_string(seed), r, 0.97);
        std::cerr << "size " << row.n << " seed " << seed << ": " << fmt(seconds, "%.2f")
                  << " s (K " << fmt(K_seconds, "%.2f") << " s)\n";
      }
      rows.push_back(row);
    }
    const auto ci      = [](const Stats &s, const char *f) { return " [" + fmt(s.ci, f) + "]"; };
    const auto reached = [](const Stats &s, const unsigned seeds)
    { return s.n < seeds ? " (" + std::to_string(s.n) + " reached)" : std::string(); };
    std::cout << "### RVE size: permeability (back-diffusion, 1 K steps; mean ± sd over seeds, 95 "
                 "% CI half-width in "
                 "brackets)\n\n"
                 "| grains | seeds | K_xx at 0.90 (m²) | K_yy / K_xx at 0.90 | K_xx at 0.95 (m²) | "
                 "K_xx at 0.98 (m²) | K_xx "
                 "at 0.995 (m²) | s / seed |\n|---|---|---|---|---|---|---|---|\n";
    for (const Row &row : rows)
    {
      const Stats s90 = stats(row.Kxx90), s95 = stats(row.Kxx95), s98 = stats(row.Kxx98),
                  s995 = stats(row.Kxx995);
      std::cout << "| " << row.n << " | " << row.seeds << " | " << pm(s90, "%.3g")
                << ci(s90, "%.2g") << " | " << pm(stats(row.ratio90), "%.3f") << " | "
                << pm(s95, "%.3g") << ci(s95, "%.2g") << " | " << pm(s98, "%.3g") << ci(s98, "%.2g")
                << " | " << pm(s995, "%.3g") << ci(s995, "%.2g") << " | "
                << fmt(median(row.seconds), "%.2f") << " |\n";
    }
    std::cout << "\n### RVE size: percolation\n\n"
                 "| grains | seeds | gs_1pct all sides | gs_1pct top | isolated at 0.995 (all) | "
                 "largest cluster at 0.995 "
                 "| clusters / grain at 0.995 | no liquid path x at gs | a cluster spans x at gs | "
                 "gs before eutectic "
                 "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row &row : rows)
    {
      const Stats g1 = stats(row.g1all), gt = stats(row.g1top), nl = stats(row.nolx),
                  sl = stats(row.solx);
      std::cout << "| " << row.n << " | " << row.seeds << " | " << pm(g1) << ci(g1, "%.4f")
                << reached(g1, row.seeds) << " | " << pm(gt) << ci(gt, "%.4f")
                << reached(gt, row.seeds) << " | " << pm(stats(row.iso995), "%.4f") << " | "
                << pm(stats(row.largest995), "%.3f") << " | " << pm(stats(row.clusters995), "%.3f")
                << " | " << pm(nl) << ci(nl, "%.4f") << reached(nl, row.seeds) << " | " << pm(sl)
                << ci(sl, "%.4f") << reached(sl, row.seeds) << " | " << pm(stats(row.gmax), "%.4f")
                << " |\n";
    }
    std::cout << "\nsize part: " << fmt(seconds_since(t_start), "%.1f") << " s wall\n";
    print_load("size, after");
  }

  // ---------------------------------------------------------------- timing
  void
  run_timing(const Options &o)
  {
    print_load("timing, before");
    std::ofstream out = csv_file(o, "study_timing.csv");
    if (out)
      out << "seed,run,wall_s,cpu_s,library_wall_s,steps,final_temperature_K\n";
    std::cout
        << "### Timing: 200 grains, back-diffusion, liquidus to gs = 0.98 (RveSolidification "
           "constructed + "
           "cool_to_solid_fraction with percolation statistics every 1 K step, no permeability)\n\n"
           "| seed | triangles | steps | wall median (min–max) (s) | CPU median (s) | T at 0.98 "
           "(K) | load before / after |\n"
           "|---|---|---|---|---|---|---|\n";
    for (const unsigned seed : { 1u, 2u, 3u })
    {
      const Topology topology = random_rve(200, seed);
      std::vector<double> wall, cpu;
      std::size_t steps = 0;
      double T          = 0;
      std::ifstream l0("/proc/loadavg");
      std::string load0;
      std::getline(l0, load0);
      for (unsigned k = 0; k < o.repeat; ++k)
      {
        const auto t0 = Clock::now();
        const auto c0 = std::clock();
        RveSolidification rve(topology, parameters(SolidificationModel::back_diffusion));
        CoolingParameters cooling;
        cooling.target_solid_fraction = 0.98;
        const CoolingResult r         = cool_to_solid_fraction(rve, cooling);
        wall.push_back(seconds_since(t0));
        cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
        steps = r.history.size() - 1;
        T     = rve.temperature();
        if (out)
          out << seed << ',' << k << ',' << wall.back() << ',' << cpu.back() << ','
              << r.wall_seconds << ',' << steps << ',' << T << '\n';
      }
      std::ifstream l1("/proc/loadavg");
      std::string load1;
      std::getline(l1, load1);
      std::cout << "| " << seed << " | " << topology.n_channels() + topology.n_boundary_faces()
                << " | " << steps << " | " << fmt(median(wall), "%.3f") << " ("
                << fmt(*std::min_element(wall.begin(), wall.end()), "%.3f") << "–"
                << fmt(*std::max_element(wall.begin(), wall.end()), "%.3f") << ") | "
                << fmt(median(cpu), "%.3f") << " | " << fmt(T, "%.1f") << " | "
                << load0.substr(0, 14) << " / " << load1.substr(0, 14) << " |\n";
    }
    print_load("timing, after");
  }
} // namespace

int
main(int argc, char **argv)
{
  Options o;
  std::vector<std::string> parts;
  const auto list = [](const std::string &s)
  {
    std::vector<unsigned> v;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
      v.push_back(std::stoul(item));
    return v;
  };
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    auto next           = [&]() { return k + 1 < argc ? std::string(argv[++k]) : std::string(); };
    if (a == "--csv")
      o.csv = next();
    else if (a == "--seeds")
      o.seeds = std::stoul(next());
    else if (a == "--repeat")
      o.repeat = std::stoul(next());
    else if (a == "--sizes")
      o.sizes = list(next());
    else if (a == "--size-seeds")
      o.size_seeds = list(next());
    else if (a == "all" || a == "path" || a == "films" || a == "steps" || a == "size" ||
             a == "timing")
      parts.push_back(a);
    else
    {
      std::cerr << "unknown argument " << a
                << " (see the comment at the top of study_solidification.cc)\n";
      return 2;
    }
  }
  if (parts.empty() || std::find(parts.begin(), parts.end(), "all") != parts.end())
    parts = { "timing", "path", "films", "steps", "size" };
  const auto t0 = Clock::now();
  try
  {
    for (const std::string &p : parts)
    {
      if (p == "timing")
        run_timing(o);
      else if (p == "path")
        run_path(o);
      else if (p == "films")
        run_films(o);
      else if (p == "steps")
        run_steps(o);
      else if (p == "size")
        run_size(o);
      std::cout << std::flush;
    }
  }
  catch (const std::exception &e)
  {
    std::cerr << "study_solidification: " << e.what() << '\n';
    return 1;
  }
  std::cout << "\npermeability: " << counters.permeability_failures << " failures"
            << (counters.permeability_failures ? " (first: " + counters.first_failure + ")"
                                               : std::string())
            << ", " << counters.n_not_spanning
            << " non-spanning directions set to K = 0 (largest |K| returned there "
            << counters.max_K_not_spanning << " K_hex(0.8)), max backward error "
            << counters.max_backward_error << ", max mass imbalance " << counters.max_mass_imbalance
            << ", max |K from inlet flux - K| / K " << counters.max_K_mismatch << "\ntotal "
            << fmt(seconds_since(t0), "%.1f") << " s\n";
  return 0;
}
