// Benchmark: the sparse direct backends of SparseSolver on RVE-shaped
// saddle-point systems, to set SolverSettings::automatic_threshold.
//
//   bench_solver [N ...] [--repeat R] [--max-seconds S] [--backends LIST]
//
// For each N (about N unknowns) builds [-P B; B^T V] on a triangulated
// m x m grid, like the RVE's network: grains at the grid nodes (two velocity
// unknowns each), pressures at the triangles (the Voronoi vertices). P
// couples each triangle with its three neighbours, V each grain component
// with its six neighbours, B each pressure with the velocities of its three
// grains; P and V are SPD, and a random symmetric diagonal scaling spreads
// the entries over 1e-3..1e3 (about 12 nonzeros per row). Then, for MUMPS
// SYM = 2, MUMPS SYM = 0, KLU and UMFPACK: analysis, first factorization,
// refactorization with new values on the same pattern (what a Newton step
// of the RVE costs) and one solve, each the median over R runs, as Markdown
// table rows for docs/benchmarks.md. A backend whose run takes longer than S
// seconds (default 30), or is estimated to take more than 2 S from the
// last size (n^1.5), is not run again. LIST is a comma-separated subset of
// mumps-sym2, mumps-sym0, klu, umfpack (default: all). Build in Release.

#include <micro/solver/sparse_solver.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace
{
  using namespace hottear::micro;
  using SparseMatrix = Eigen::SparseMatrix<double>;
  using Triplet      = Eigen::Triplet<double>;

  double
  median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }

  std::string
  load_average()
  {
    std::ifstream in("/proc/loadavg");
    std::string   one, five, fifteen;
    in >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
  }

  /** Peak resident set size of this process so far, in MiB (VmHWM). */
  double
  peak_memory_mib()
  {
    std::ifstream in("/proc/self/status");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("VmHWM:", 0) == 0)
        return std::stod(line.substr(6)) / 1024.;
    return -1;
  }

  /** Adds a symmetric coupling -w between a and b and +w to both diagonals (a Laplacian edge). */
  void
  add_link(const int a, const int b, const double w, std::vector<Triplet> &t)
  {
    t.emplace_back(a, a, w);
    t.emplace_back(b, b, w);
    t.emplace_back(a, b, -w);
    t.emplace_back(b, a, -w);
  }

  /**
   * The saddle-point system on an m x m grid of grains (see the file
   * header); @p seed draws the values, the pattern depends on m only.
   */
  SparseMatrix
  rve_like_matrix(const int m, const unsigned seed)
  {
    std::mt19937                           random(seed);
    std::uniform_real_distribution<double> weight(0.1, 1.0), coupling(-0.5, 0.5),
      exponent(-1.5, 1.5);
    const int n_grains    = m * m;
    const int n_triangles = 2 * (m - 1) * (m - 1);
    const int n_p         = n_triangles;
    const int n           = n_p + 2 * n_grains;
    auto      grain       = [m](const int i, const int j) { return i + m * j; };
    // Triangles of square (i, j): 2k is the lower-right one, 2k+1 the upper-left one.
    auto triangle = [m](const int i, const int j, const int half) {
      return 2 * (i + (m - 1) * j) + half;
    };
    auto velocity = [n_p](const int g, const int component) { return n_p + 2 * g + component; };

    std::vector<Triplet> t;
    t.reserve(14 * static_cast<std::size_t>(n));
    for (int j = 0; j + 1 < m; ++j)
      for (int i = 0; i + 1 < m; ++i)
        {
          const int lower = triangle(i, j, 0), upper = triangle(i, j, 1);
          // Pressure block -P: the two halves share the diagonal, the lower
          // one its right neighbour's upper half, the upper one the lower
          // half above.
          std::vector<Triplet> p;
          add_link(lower, upper, weight(random), p);
          if (i + 2 < m)
            add_link(lower, triangle(i + 1, j, 1), weight(random), p);
          if (j + 2 < m)
            add_link(upper, triangle(i, j + 1, 0), weight(random), p);
          for (const Triplet &e : p)
            t.emplace_back(e.row(), e.col(), -e.value());
          // B: each pressure with both velocity components of its three grains.
          const int corners[2][3] = { { grain(i, j), grain(i + 1, j), grain(i + 1, j + 1) },
                                      { grain(i, j), grain(i + 1, j + 1), grain(i, j + 1) } };
          for (int half = 0; half < 2; ++half)
            for (const int g : corners[half])
              for (int c = 0; c < 2; ++c)
                {
                  const double b = coupling(random);
                  t.emplace_back(half ? upper : lower, velocity(g, c), b);
                  t.emplace_back(velocity(g, c), half ? upper : lower, b);
                }
        }
    // Velocity block V: each component with the same component of the six
    // neighbours (grid edges and one diagonal), plus a shift to make it SPD.
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        for (int c = 0; c < 2; ++c)
          {
            const int a = velocity(grain(i, j), c);
            t.emplace_back(a, a, 0.2 * weight(random));
            if (i + 1 < m)
              add_link(a, velocity(grain(i + 1, j), c), weight(random), t);
            if (j + 1 < m)
              add_link(a, velocity(grain(i, j + 1), c), weight(random), t);
            if (i + 1 < m && j + 1 < m)
              add_link(a, velocity(grain(i + 1, j + 1), c), weight(random), t);
          }
    for (int k = 0; k < n_p; ++k)
      t.emplace_back(k, k, -0.2 * weight(random));

    SparseMatrix matrix(n, n);
    matrix.setFromTriplets(t.begin(), t.end());
    Eigen::VectorXd s(n);
    for (int k = 0; k < n; ++k)
      s[k] = std::pow(10., exponent(random));
    matrix = s.asDiagonal() * matrix * s.asDiagonal();
    matrix.makeCompressed();
    return matrix;
  }

  /** Grid size m whose system has about @p n unknowns (2 (m - 1)^2 pressures, 2 m^2 velocities). */
  int
  grid_size(const unsigned n)
  {
    auto unknowns = [](const long m) { return 2 * (m - 1) * (m - 1) + 2 * m * m; };
    long m        = 3;
    const long wanted = n;
    while (std::abs(unknowns(m + 1) - wanted) < std::abs(unknowns(m) - wanted))
      ++m;
    return static_cast<int>(m);
  }

  struct Configuration
  {
    const char    *name;
    const char    *key;
    SolverBackend  backend;
    MatrixSymmetry symmetry;
    bool           skipped = false;
    /** Wall time of one run (analysis + factorizations + solve) at the last size, and that size. */
    double last_seconds = 0;
    double last_size    = 0;
  };

  struct Timings
  {
    std::vector<double> analysis, factorization, refactorization, solve, backward_error;
  };
} // namespace

int
main(int argc, char **argv)
{
  std::vector<unsigned> sizes;
  unsigned              repeat      = 5;
  double                max_seconds = 30;
  std::string           backends    = "mumps-sym2,mumps-sym0,klu,umfpack";
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--repeat") == 0 && k + 1 < argc)
      repeat = std::stoul(argv[++k]);
    else if (std::strcmp(argv[k], "--max-seconds") == 0 && k + 1 < argc)
      max_seconds = std::stod(argv[++k]);
    else if (std::strcmp(argv[k], "--backends") == 0 && k + 1 < argc)
      backends = argv[++k];
    else
      sizes.push_back(std::stoul(argv[k]));
  if (sizes.empty())
    sizes = { 1000, 10000, 100000, 1000000 };

  std::vector<Configuration> configurations = {
    { "MUMPS SYM=2", "mumps-sym2", SolverBackend::mumps, MatrixSymmetry::symmetric_indefinite },
    { "MUMPS SYM=0", "mumps-sym0", SolverBackend::mumps, MatrixSymmetry::unsymmetric },
    { "KLU", "klu", SolverBackend::klu, MatrixSymmetry::symmetric_indefinite },
    { "UMFPACK", "umfpack", SolverBackend::umfpack, MatrixSymmetry::symmetric_indefinite },
  };
  backends = "," + backends + ",";
  configurations.erase(std::remove_if(configurations.begin(),
                                      configurations.end(),
                                      [&](const Configuration &c) {
                                        return backends.find(std::string(",") + c.key + ",") ==
                                               std::string::npos;
                                      }),
                       configurations.end());

  std::cout << "load average at start: " << load_average() << ", repeats: " << repeat << "\n\n"
            << "| unknowns | nnz/row | backend | analysis (s) | factorization (s) | "
               "refactorization (s) | solve (s) | componentwise backward error |\n"
               "|---|---|---|---|---|---|---|---|\n"
            << std::flush;
  for (const unsigned size : sizes)
    {
      const int          m      = grid_size(size);
      const SparseMatrix first  = rve_like_matrix(m, 1);
      const SparseMatrix second = rve_like_matrix(m, 2);
      const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(first.rows(), -1, 1);
      const double       per_row = static_cast<double>(first.nonZeros()) / first.rows();
      for (Configuration &c : configurations)
        {
          char row_start[128];
          std::snprintf(row_start, sizeof row_start, "| %ld | %.1f | %s |",
                        static_cast<long>(first.rows()), per_row, c.name);
          // Sparse factorizations of planar graphs grow like n^1.5 at best.
          const double estimate =
            c.last_size > 0 ? c.last_seconds * std::pow(first.rows() / c.last_size, 1.5) : 0;
          if (c.skipped)
            {
              std::cout << row_start << " skipped (over " << max_seconds
                        << " s or failed at a smaller size) | | | | |\n"
                        << std::flush;
              continue;
            }
          if (estimate > 2 * max_seconds)
            {
              c.skipped = true;
              std::cout << row_start << " skipped (one run estimated at " << std::lround(estimate)
                        << " s) | | | | |\n"
                        << std::flush;
              continue;
            }
          Timings timings;
          try
            {
              for (unsigned r = 0; r < repeat; ++r)
                {
                  SolverSettings settings;
                  settings.backend  = c.backend;
                  settings.symmetry = c.symmetry;
                  SparseSolver solver(settings);
                  solver.factorize(first);
                  const SolverStatistics after_first = solver.statistics();
                  solver.factorize(second);
                  const SolverStatistics after_second = solver.statistics();
                  solver.solve(rhs);
                  const SolverStatistics &s = solver.statistics();
                  timings.analysis.push_back(s.analysis_seconds);
                  timings.factorization.push_back(after_first.factorization_seconds);
                  timings.refactorization.push_back(after_second.factorization_seconds -
                                                    after_first.factorization_seconds);
                  timings.solve.push_back(s.solve_seconds);
                  timings.backward_error.push_back(s.last_componentwise_backward_error);
                  const double total =
                    s.analysis_seconds + s.factorization_seconds + s.solve_seconds;
                  c.last_seconds     = r == 0 ? total : std::min(c.last_seconds, total);
                  c.last_size        = first.rows();
                  if (total > max_seconds)
                    {
                      c.skipped = true;
                      break;
                    }
                }
              const std::size_t n_runs = timings.analysis.size();
              const std::string runs =
                n_runs == repeat ? "" :
                n_runs == 1      ? " (1 run, over the time limit)" :
                                   " (" + std::to_string(n_runs) + " runs, over the time limit)";
              char row[256];
              std::snprintf(row, sizeof row, " %.3g | %.3g | %.3g | %.3g | %.1e%s |\n",
                            median(timings.analysis), median(timings.factorization),
                            median(timings.refactorization), median(timings.solve),
                            *std::max_element(timings.backward_error.begin(),
                                              timings.backward_error.end()),
                            runs.c_str());
              std::cout << row_start << row << std::flush;
            }
          catch (const SolverError &e)
            {
              std::cout << row_start << " failed: " << e.what() << " | | | | |\n" << std::flush;
              c.skipped = true;
            }
        }
    }
  std::cout << "\nload average at end: " << load_average() << ", peak RSS " << peak_memory_mib()
            << " MiB\n";
}
