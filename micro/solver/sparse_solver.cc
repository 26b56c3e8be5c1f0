#include <micro/base/format.h>
#include <micro/solver/factorization.h>
#include <micro/solver/mpi_session.h>

#include <cstdint>
#include <micro/solver/sparse_solver.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>

namespace hottear::micro
{
  namespace
  {
    /** Adds the wall time of its scope to a statistics entry, also when an exception leaves it. */
    class ScopedTimer
    {
    public:
      explicit ScopedTimer(double &seconds)
          : seconds(seconds), start(std::chrono::steady_clock::now())
      {
      }

      ~ScopedTimer()
      {
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }

    private:
      double &seconds;
      std::chrono::steady_clock::time_point start;
    };

    std::string
    display_name(const SolverBackend backend)
    {
      switch (backend)
      {
      case SolverBackend::mumps:
        return "MUMPS";
      case SolverBackend::klu:
        return "KLU";
      case SolverBackend::umfpack:
        return "UMFPACK";
      case SolverBackend::automatic:
      default:
        return "automatic";
      }
    }

    std::unique_ptr<Factorization>
    make_factorization(const SolverBackend backend, const SolverSettings &settings)
    {
      switch (backend)
      {
      case SolverBackend::mumps:
        return make_mumps_factorization(settings.symmetry, settings.backend_scaling);
      case SolverBackend::klu:
        return make_klu_factorization(settings.backend_scaling);
      case SolverBackend::umfpack:
        return make_umfpack_factorization(settings.backend_scaling);
      case SolverBackend::automatic:
      default:
        assert(false && "make_factorization needs a resolved backend");
        return nullptr;
      }
    }

    bool
    same_pattern(const SparseMatrixCSC &a, const SparseMatrixCSC &b)
    {
      return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
             std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
             std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
    }

    /**
     * A fingerprint of a compressed sparsity pattern: its sizes and two
     * independent 64-bit hashes of the column starts and row indices.
     * Keeping it instead of a copy of the pattern saves 0.25 GB at 10^6
     * grains; two different patterns with equal sizes collide with
     * probability about 2^-128.
     */
    struct Pattern
    {
      Eigen::Index rows = -1, cols = -1, nonzeros = -1;
      std::uint64_t hash[2] = { 0, 0 };

      bool
      operator==(const Pattern &other) const
      {
        return rows == other.rows && cols == other.cols && nonzeros == other.nonzeros &&
               hash[0] == other.hash[0] && hash[1] == other.hash[1];
      }
    };

    /** The fingerprint of compressed @p matrix (one pass over its indices). */
    Pattern
    pattern_of(const SparseMatrixCSC &matrix)
    {
      Pattern p;
      p.rows     = matrix.rows();
      p.cols     = matrix.cols();
      p.nonzeros = matrix.nonZeros();
      // FNV-1a over 32-bit words, and a multiply-xorshift mix of (position, value).
      std::uint64_t a = 1469598103934665603ull, b = 0x9e3779b97f4a7c15ull;
      const auto add  = [&](const std::uint64_t position, const int value) {
        const std::uint64_t v = static_cast<std::uint32_t>(value);
        a                     = (a ^ v) * 1099511628211ull;
        std::uint64_t z       = (position << 32 | v) + 0x9e3779b97f4a7c15ull;
        z                     = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z                     = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        b                     = (b ^ z ^ (z >> 31)) * 0x100000001b3ull + 1;
      };
      for (Eigen::Index j = 0; j <= matrix.cols(); ++j)
        add(static_cast<std::uint64_t>(j), matrix.outerIndexPtr()[j]);
      for (Eigen::Index k = 0; k < matrix.nonZeros(); ++k)
        add(static_cast<std::uint64_t>(k) + (1ull << 31), matrix.innerIndexPtr()[k]);
      p.hash[0] = a;
      p.hash[1] = b;
      return p;
    }

    bool
    same_pattern(const SparseMatrixCSC &a, const Pattern &p)
    {
      return a.isCompressed() && a.rows() == p.rows && a.cols() == p.cols &&
             a.nonZeros() == p.nonzeros && pattern_of(a) == p;
    }

    /**
     * Throws if an entry of @p matrix is not finite, or if a row or a column
     * holds no nonzero value: the matrix is singular whatever the backend,
     * and the unknown is known exactly (backends would name some pivot of
     * their own ordering).
     */
    void
    check_matrix_values(const SparseMatrixCSC &matrix)
    {
      const int n = static_cast<int>(matrix.cols());
      std::vector<char> row_has_value(n, 0);
      for (int j = 0; j < n; ++j)
      {
        bool column_has_value = false;
        for (SparseMatrixCSC::InnerIterator entry(matrix, j); entry; ++entry)
        {
          if (!std::isfinite(entry.value()))
            throw SolverError("sparse solver: non-finite matrix entry (" +
                                  std::to_string(entry.row()) + ", " + std::to_string(j) +
                                  ") = " + format_number(entry.value()),
                              static_cast<unsigned>(j));
          if (entry.value() != 0)
          {
            column_has_value           = true;
            row_has_value[entry.row()] = 1;
          }
        }
        if (!column_has_value)
          throw SolverError("sparse solver: singular matrix, column " + std::to_string(j) +
                                " has no nonzero entry (unknown " + std::to_string(j) +
                                " does not appear in any equation)",
                            static_cast<unsigned>(j));
      }
      const auto zero_row = std::find(row_has_value.begin(), row_has_value.end(), 0);
      if (zero_row != row_has_value.end())
      {
        const auto i = static_cast<unsigned>(zero_row - row_has_value.begin());
        throw SolverError("sparse solver: singular matrix, row " + std::to_string(i) +
                              " has no nonzero entry (equation " + std::to_string(i) +
                              " involves no unknown)",
                          i);
      }
    }

    /** ||A||_inf, the largest absolute row sum. */
    double
    infinity_norm(const SparseMatrixCSC &matrix)
    {
      Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(matrix.rows());
      for (int j = 0; j < matrix.outerSize(); ++j)
        for (SparseMatrixCSC::InnerIterator entry(matrix, j); entry; ++entry)
          row_sums[entry.row()] += std::abs(entry.value());
      return row_sums.size() > 0 ? row_sums.maxCoeff() : 0.;
    }

#ifndef NDEBUG
    bool
    is_symmetric(const SparseMatrixCSC &matrix)
    {
      // Non-finite entries are reported by check_matrix_values.
      if (matrix.nonZeros() == 0 || !matrix.coeffs().allFinite())
        return true;
      const SparseMatrixCSC transpose  = matrix.transpose();
      const SparseMatrixCSC difference = matrix - transpose;
      const double largest             = matrix.coeffs().abs().maxCoeff();
      return difference.nonZeros() == 0 || difference.coeffs().abs().maxCoeff() <= 1e-12 * largest;
    }
#endif
  } // namespace

  class SparseSolver::Implementation
  {
  public:
    explicit Implementation(const SolverSettings &settings) : settings(settings)
    {
      statistics.backend = to_string(settings.backend);
    }

    void
    factorize(const Eigen::SparseMatrix<double> &new_matrix, bool borrow);

    void
    solve(const Eigen::VectorXd &rhs, Eigen::VectorXd &x);

    /** The next factorize() analyses and pivots afresh. */
    void
    forget()
    {
      analysed   = false;
      factorized = false;
    }

    const SolverSettings settings;
    /** Residual and |A| |x| of the last solve, kept to allocate nothing per solve. */
    Eigen::VectorXd residual, magnitude;
    SolverStatistics statistics;

  private:
    /** Normwise and componentwise backward errors of @p x into the statistics. */
    void
    record_backward_errors(const Eigen::VectorXd &x, const Eigen::VectorXd &rhs);

    /** The backend actually used (never automatic once something was factorized). */
    SolverBackend backend = SolverBackend::automatic;
    std::unique_ptr<Factorization> factorization;
    /** The matrix factorized: owned (a copy of the one passed) or borrowed from the caller. */
    const SparseMatrixCSC *matrix_in_use = nullptr;
    SparseMatrixCSC owned;
    /** The pattern analysed. */
    Pattern pattern;
    double matrix_norm = 0;
    bool analysed      = false;
    bool factorized    = false;
  };

  void
  SparseSolver::Implementation::factorize(const Eigen::SparseMatrix<double> &new_matrix,
                                          const bool borrow)
  {
    if (new_matrix.rows() != new_matrix.cols())
      throw SolverError("sparse solver: the matrix is not square (" +
                        std::to_string(new_matrix.rows()) + " rows, " +
                        std::to_string(new_matrix.cols()) + " columns)");
    if (new_matrix.rows() == 0)
      throw SolverError("sparse solver: the matrix is empty (0 unknowns)");
    assert(
        (settings.symmetry != MatrixSymmetry::symmetric_indefinite || is_symmetric(new_matrix)) &&
        "symmetric_indefinite needs a symmetric matrix (both triangles)");

    factorized = false;
    const SolverBackend wanted =
        resolve_backend(settings, static_cast<unsigned>(new_matrix.rows()));
    if (factorization == nullptr || wanted != backend)
    {
      factorization.reset();
      analysed           = false;
      factorization      = make_factorization(wanted, settings);
      backend            = wanted;
      statistics.backend = to_string(backend);
    }
    if (borrow && new_matrix.isCompressed())
    {
      // The caller keeps the matrix alive and unchanged until the last
      // solve: no copy (at 10^6 grains the copy was 0.7 GB). Only the
      // pattern's fingerprint is kept, to see whether the analysis holds.
      if (analysed && !same_pattern(new_matrix, pattern))
        analysed = false;
      if (!analysed)
        pattern = pattern_of(new_matrix);
      matrix_in_use = &new_matrix;
      owned.resize(0, 0);
      owned.data().squeeze();
    }
    // Same pattern (the common case in time stepping): copy the values into
    // the kept matrix, no allocation (first touch of a fresh copy costs
    // ~0.5 s at 10^7 nonzeros on this VM).
    else if (analysed && matrix_in_use == &owned && new_matrix.isCompressed() &&
             same_pattern(new_matrix, owned))
      std::copy(
          new_matrix.valuePtr(), new_matrix.valuePtr() + new_matrix.nonZeros(), owned.valuePtr());
    else
    {
      SparseMatrixCSC copy(new_matrix);
      copy.makeCompressed();
      if (analysed && !same_pattern(copy, pattern))
        analysed = false;
      owned         = std::move(copy);
      matrix_in_use = &owned;
      if (!analysed)
        pattern = pattern_of(owned);
    }
    const SparseMatrixCSC &matrix = *matrix_in_use;

    check_matrix_values(matrix);
    if (!analysed)
    {
      {
        ScopedTimer timer(statistics.analysis_seconds);
        factorization->analyse(matrix);
      }
      analysed = true;
      ++statistics.n_analyses;
    }
    {
      ScopedTimer timer(statistics.factorization_seconds);
      factorization->factorize(matrix);
    }
    ++statistics.n_factorizations;
    statistics.last_delayed_pivots           = factorization->delayed_pivots();
    statistics.last_factorization_memory_mib = factorization->memory_mib();
    matrix_norm                              = infinity_norm(matrix);
    factorized                               = true;
  }

  void
  SparseSolver::Implementation::solve(const Eigen::VectorXd &rhs, Eigen::VectorXd &x)
  {
    if (!factorized)
      throw SolverError("sparse solver: solve without a successful factorization (call "
                        "factorize first; the last one failed or none was done)");
    const SparseMatrixCSC &matrix = *matrix_in_use;
    if (rhs.size() != matrix.rows())
      throw SolverError("sparse solver: the right-hand side has " + std::to_string(rhs.size()) +
                        " entries, the matrix " + std::to_string(matrix.rows()) + " rows");

    for (Eigen::Index i = 0; i < rhs.size(); ++i)
      if (!std::isfinite(rhs[i]))
        throw SolverError("sparse solver: non-finite right-hand side entry " + std::to_string(i) +
                              " (" + format_number(rhs[i]) + ")",
                          static_cast<unsigned>(i));

    x = rhs;
    {
      ScopedTimer timer(statistics.solve_seconds);
      factorization->solve(matrix, x);
    }
    ++statistics.n_solves;

    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]))
        throw SolverError(display_name(backend) + " solve failed: non-finite solution at unknown " +
                              std::to_string(i) + " (" + format_number(x[i]) + ")",
                          static_cast<unsigned>(i));

    record_backward_errors(x, rhs);
  }

  void
  SparseSolver::Implementation::record_backward_errors(const Eigen::VectorXd &x,
                                                       const Eigen::VectorXd &rhs)
  {
    // One pass over the matrix for the residual A x - b and for |A| |x|.
    const SparseMatrixCSC &matrix = *matrix_in_use;
    residual                      = -rhs;
    magnitude                     = rhs.cwiseAbs();
    for (int j = 0; j < matrix.outerSize(); ++j)
      for (SparseMatrixCSC::InnerIterator entry(matrix, j); entry; ++entry)
      {
        residual[entry.row()] += entry.value() * x[j];
        magnitude[entry.row()] += std::abs(entry.value() * x[j]);
      }
    const double normwise_denominator =
        matrix_norm * x.lpNorm<Eigen::Infinity>() + rhs.lpNorm<Eigen::Infinity>();
    const double normwise =
        normwise_denominator > 0 ? residual.lpNorm<Eigen::Infinity>() / normwise_denominator : 0.;
    double componentwise = 0;
    for (Eigen::Index i = 0; i < residual.size(); ++i)
      if (magnitude[i] > 0)
        componentwise = std::max(componentwise, std::abs(residual[i]) / magnitude[i]);

    statistics.last_backward_error = normwise;
    statistics.max_backward_error  = std::max(statistics.max_backward_error, normwise);
    statistics.last_componentwise_backward_error = componentwise;
    statistics.max_componentwise_backward_error =
        std::max(statistics.max_componentwise_backward_error, componentwise);
  }

  SparseSolver::SparseSolver(const SolverSettings &settings)
      : implementation(std::make_unique<Implementation>(settings))
  {
  }

  void
  SparseSolver::prepare(const unsigned expected_unknowns)
  {
    if (resolve_backend(implementation->settings, expected_unknowns) == SolverBackend::mumps)
      ensure_mpi_initialized();
  }

  SparseSolver::~SparseSolver() = default;

  void
  SparseSolver::factorize(const Eigen::SparseMatrix<double> &matrix)
  {
    implementation->factorize(matrix, false);
  }

  void
  SparseSolver::factorize_borrowed(const Eigen::SparseMatrix<double> &matrix)
  {
    implementation->factorize(matrix, true);
  }

  Eigen::VectorXd
  SparseSolver::solve(const Eigen::VectorXd &rhs)
  {
    Eigen::VectorXd x;
    implementation->solve(rhs, x);
    return x;
  }

  void
  SparseSolver::solve(const Eigen::VectorXd &rhs, Eigen::VectorXd &x)
  {
    implementation->solve(rhs, x);
  }

  void
  SparseSolver::forget_factorization()
  {
    implementation->forget();
  }

  const SolverStatistics &
  SparseSolver::statistics() const
  {
    return implementation->statistics;
  }

  SolverBackend
  resolve_backend(const SolverSettings &settings, const unsigned n_unknowns)
  {
    if (settings.backend != SolverBackend::automatic)
      return settings.backend;
    return n_unknowns < settings.automatic_threshold ? SolverBackend::klu : SolverBackend::mumps;
  }

  std::string
  to_string(const SolverBackend backend)
  {
    switch (backend)
    {
    case SolverBackend::automatic:
      return "automatic";
    case SolverBackend::mumps:
      return "mumps";
    case SolverBackend::klu:
      return "klu";
    case SolverBackend::umfpack:
    default:
      return "umfpack";
    }
  }
} // namespace hottear::micro
