// Benchmark: the periodic RVE under a macroscopic load (issue 14).
//
//   bench_macro_load [N ...] [--repeat R]
//
// Per N (default 200 1000 5000 20000), medians over R runs (default 7) in
// one process, Release: one solve (assembly + factorization + solve), the
// tangent after it (three more right-hand sides on the factorization), a
// GranularRve advance over a macroscopic step of 0.1 % strain (|D|_F dt =
// 1e-3, uniform g = 0.92; the second advance of an RVE, as in a coupled run:
// the first also builds the layout), and save + load of its state. Prints Markdown
// table rows for docs/benchmarks.md.

#include <micro/mechanics/macro_load.h>
#include <micro/rve/granular_rve.h>
#include <micro/solid/solid_state.h>
#include <micro/tessellation/tessellation.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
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

  double
  since(const Clock::time_point t)
  {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
} // namespace

int
main(int argc, char **argv)
{
  using namespace hottear::micro;
  std::vector<unsigned> sizes;
  unsigned repeat = 7;
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--repeat") == 0 && k + 1 < argc)
      repeat = std::stoul(argv[++k]);
    else
      sizes.push_back(std::stoul(argv[k]));
  if (sizes.empty())
    sizes = { 200, 1000, 5000, 20000 };

  std::printf("| grains | solve (ms) | tangent (ms) | tangent / solve | advance 0.1 %% (ms) | micro steps (engine solves) | "
              "save + load (ms) | state file (kB) |\n|---|---|---|---|---|---|---|---|\n");
  for (const unsigned n : sizes)
  {
    GranularRveParameters p;
    p.nuclei.n_grains = n;
    p.nuclei.seed     = 1;
    p.solid_fraction  = 0.92;
    const std::array<double, 3> d = { { 4e-3, -4e-3, 1e-3 } };
    const Eigen::Matrix2d D       = strain_rate_tensor(d);
    const double rate             = D.norm();

    // One solve and the tangent on its factorization, at the reference state.
    const Topology topology = tessellate(generate_random_nuclei(p.nuclei), BoundaryKind::periodic);
    const SolidState solid  = uniform_solid_state(topology, p.solid_fraction);
    NetworkSystem system(topology, solid, MechanicsParameters());
    const NetworkState state            = reference_state(topology);
    const BoundaryConditions conditions = macro_conditions(D, 0);
    NetworkSolution solution;
    system.solve(state, conditions, {}, solution); // layout and analysis once
    std::vector<double> solve, tangent, advance, advance_cpu, io, io_cpu;
    std::size_t bytes = 0;
    unsigned steps    = 0, solves = 0;
    for (unsigned r = 0; r < repeat; ++r)
    {
      auto t = Clock::now();
      system.solve(state, conditions, {}, solution);
      solve.push_back(since(t));
      t = Clock::now();
      const Eigen::Matrix3d T = system.macro_tangent(state, conditions);
      tangent.push_back(since(t));
      if (!(T(0, 0) > 0))
        std::fprintf(stderr, "unexpected tangent\n");
    }
    for (unsigned r = 0; r < repeat; ++r)
    {
      GranularRve rve(p);
      MacroInput input;
      input.strain_rate = d;
      rve.advance(input, 1e-3 / rate); // the first advance also builds the layout and analysis
      const unsigned solves_before = rve.n_solves();
      auto t                       = Clock::now();
      const std::clock_t c0        = std::clock();
      const MacroOutput out        = rve.advance(input, 1e-3 / rate);
      advance.push_back(since(t));
      advance_cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
      steps  = out.n_steps;
      solves = rve.n_solves() - solves_before;
      if (out.status != MicroStatus::ok)
        std::fprintf(stderr, "N = %u: %s\n", n, out.reason.c_str());
      t                     = Clock::now();
      const std::clock_t c1 = std::clock();
      std::stringstream file;
      rve.save(file);
      const double save_s   = since(t);
      const double save_cpu = double(std::clock() - c1) / CLOCKS_PER_SEC;
      bytes               = file.str().size();
      GranularRve copy(p); // its construction (tessellation) is not part of save + load
      t                     = Clock::now();
      const std::clock_t c2 = std::clock();
      copy.load(file);
      io.push_back(save_s + since(t));
      io_cpu.push_back(save_cpu + double(std::clock() - c2) / CLOCKS_PER_SEC);
    }
    std::printf("| %u | %.3g | %.3g | %.2f | %.3g | %u (%u) | %.3g | %.0f |\n",
                n,
                1e3 * median(solve),
                1e3 * median(tangent),
                median(tangent) / median(solve),
                1e3 * median(advance),
                steps,
                solves,
                1e3 * median(io),
                bytes / 1024.);
    std::printf("<!-- N = %u: process CPU time: advance %.3g ms (wall %.3g), save + load %.3g ms (wall %.3g) -->\n",
                n, 1e3 * median(advance_cpu), 1e3 * median(advance), 1e3 * median(io_cpu), 1e3 * median(io));
    std::fflush(stdout);
  }
  return 0;
}
