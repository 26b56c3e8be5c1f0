// Benchmark: nuclei generation, tessellation and topology of large RVEs.
//
//   bench_tessellation [N ...] [--repeat R] [--periodic]
//
// Prints one line per N with the median wall times over R runs (nuclei,
// tessellation + topology) and the peak resident memory, as a Markdown
// table row for docs/benchmarks.md. Build in Release.

#include <micro/microstructure/nuclei.h>
#include <micro/tessellation/tessellation.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  using Clock = std::chrono::steady_clock;

  double
  median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }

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
} // namespace

int
main(int argc, char **argv)
{
  using namespace hottear::micro;
  std::vector<unsigned> sizes;
  unsigned repeat = 3;
  bool periodic   = false;
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--repeat") == 0 && k + 1 < argc)
      repeat = std::stoul(argv[++k]);
    else if (std::strcmp(argv[k], "--periodic") == 0)
      periodic = true;
    else
      sizes.push_back(std::stoul(argv[k]));
  if (sizes.empty())
    sizes = { 1000, 10000, 100000, 1000000 };

  std::cout << "| N | boundary | nuclei (s) | tessellation + topology (s) | per grain (us) | "
               "CGAL Delaunay alone (s) | ratio | channels | peak RSS (MiB) |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  for (const unsigned n : sizes)
  {
    std::vector<double> t_nuclei, t_tessellation, t_delaunay;
    unsigned n_channels = 0;
    for (unsigned r = 0; r < repeat; ++r)
    {
      RandomNucleiParameters p;
      p.n_grains        = n;
      p.seed            = 1 + r;
      const auto t0     = Clock::now();
      const auto nuclei = generate_random_nuclei(p);
      const auto t1     = Clock::now();
      const auto topology =
          tessellate(nuclei, periodic ? BoundaryKind::periodic : BoundaryKind::box);
      const auto t2 = Clock::now();
      n_channels    = topology.n_channels();
      // Reference in the same run: CGAL's own range insertion of the
      // same points into a plain Delaunay triangulation.
      {
        using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
        std::vector<Kernel::Point_2> points;
        points.reserve(n);
        for (const auto &q : nuclei.positions)
          points.emplace_back(q.x(), q.y());
        const auto t3 = Clock::now();
        CGAL::Delaunay_triangulation_2<Kernel> dt(points.begin(), points.end());
        t_delaunay.push_back(std::chrono::duration<double>(Clock::now() - t3).count());
      }
      t_nuclei.push_back(std::chrono::duration<double>(t1 - t0).count());
      t_tessellation.push_back(std::chrono::duration<double>(t2 - t1).count());
    }
    const double t = median(t_tessellation);
    const double d = median(t_delaunay);
    std::printf("| %u | %s | %.3f | %.3f | %.2f | %.3f | %.1f | %u | %.0f |\n",
                n,
                periodic ? "periodic" : "box",
                median(t_nuclei),
                t,
                1e6 * t / n,
                d,
                t / d,
                n_channels,
                peak_memory_mib());
    std::fflush(stdout);
  }
  return 0;
}
