// SuiteSparse KLU backend of SparseSolver: BTF + AMD ordering once per
// pattern, a pivoting factorization the first time, refactorizations with
// the same pivot sequence afterwards while they stay stable.

#include <micro/solver/factorization.h>

#include <klu.h>

#include <limits>
#include <string>

namespace hottear::micro
{
  namespace
  {
    std::string
    describe_status(const int status)
    {
      switch (status)
      {
      case KLU_SINGULAR:
        return "numerically singular matrix";
      case KLU_OUT_OF_MEMORY:
        return "out of memory";
      case KLU_INVALID:
        return "invalid matrix";
      case KLU_TOO_LARGE:
        return "integer overflow, matrix too large";
      default:
        return "status " + std::to_string(status);
      }
    }

    // KLU takes non-const pointers but does not write through them.
    int *
    outer(const SparseMatrixCSC &matrix)
    {
      return const_cast<int *>(matrix.outerIndexPtr());
    }

    int *
    inner(const SparseMatrixCSC &matrix)
    {
      return const_cast<int *>(matrix.innerIndexPtr());
    }

    double *
    values(const SparseMatrixCSC &matrix)
    {
      return const_cast<double *>(matrix.valuePtr());
    }

    class KluFactorization : public Factorization
    {
    public:
      explicit KluFactorization(const bool backend_scaling)
      {
        klu_defaults(&common);
        common.scale = backend_scaling ? 2 : 0; // max row scaling (KLU's default) or none
      }

      ~KluFactorization() override
      {
        free_factors();
      }

      KluFactorization(const KluFactorization &) = delete;
      KluFactorization &
      operator=(const KluFactorization &) = delete;

      void
      analyse(const SparseMatrixCSC &matrix) override
      {
        free_factors();
        const int n = static_cast<int>(matrix.rows());
        symbolic    = klu_analyze(n, outer(matrix), inner(matrix), &common);
        if (symbolic == nullptr)
          throw SolverError("KLU analysis failed: " + describe_status(common.status));
      }

      void
      factorize(const SparseMatrixCSC &matrix) override
      {
        if (numeric != nullptr)
          {
            if (refactor(matrix))
              return;
            // The old pivot sequence is unusable for these values: pivot again.
            klu_free_numeric(&numeric, &common);
          }
        numeric = klu_factor(outer(matrix), inner(matrix), values(matrix), symbolic, &common);
        if (numeric == nullptr)
          {
            const int column = common.singular_col;
            if (common.status == KLU_SINGULAR && column >= 0 && column < matrix.cols())
              throw SolverError("KLU factorization failed: " + describe_status(common.status) +
                                  ", first zero pivot at unknown " + std::to_string(column),
                                static_cast<unsigned>(column));
            throw SolverError("KLU factorization failed: " + describe_status(common.status));
          }
        klu_rgrowth(outer(matrix), inner(matrix), values(matrix), symbolic, numeric, &common);
        pivoting_rgrowth = common.rgrowth;
      }

      void
      solve(const SparseMatrixCSC &matrix, Eigen::VectorXd &rhs) override
      {
        const int n = static_cast<int>(matrix.rows());
        if (!klu_solve(symbolic, numeric, n, 1, rhs.data(), &common))
          throw SolverError("KLU solve failed: " + describe_status(common.status));
      }

    private:
      /**
       * Refactorizes with the pivot sequence of the last pivoting
       * factorization; false if that breaks down (a zero pivot), or leaves
       * a tiny pivot or a pivot growth 100 times worse than with pivoting.
       */
      bool
      refactor(const SparseMatrixCSC &matrix)
      {
        if (!klu_refactor(outer(matrix), inner(matrix), values(matrix), symbolic, numeric, &common))
          return false;
        // Both are O(n + nnz), small against the refactorization.
        klu_rcond(symbolic, numeric, &common);
        klu_rgrowth(outer(matrix), inner(matrix), values(matrix), symbolic, numeric, &common);
        const double eps = std::numeric_limits<double>::epsilon();
        return common.rcond > eps && common.rgrowth > 1e-2 * pivoting_rgrowth;
      }

      void
      free_factors()
      {
        if (numeric != nullptr)
          klu_free_numeric(&numeric, &common);
        if (symbolic != nullptr)
          klu_free_symbolic(&symbolic, &common);
      }

      klu_common    common;
      klu_symbolic *symbolic = nullptr;
      klu_numeric  *numeric  = nullptr;
      /** Reciprocal pivot growth of the last pivoting factorization. */
      double pivoting_rgrowth = 0;
    };
  } // namespace

  std::unique_ptr<Factorization>
  make_klu_factorization(const bool backend_scaling)
  {
    return std::make_unique<KluFactorization>(backend_scaling);
  }
} // namespace hottear::micro
