// SuiteSparse UMFPACK backend of SparseSolver: symbolic analysis once per
// pattern, a numeric factorization (with pivoting) for every new set of
// values, solves with UMFPACK's default iterative refinement.

#include <micro/solver/factorization.h>

#include <umfpack.h>

#include <string>
#include <vector>

namespace hottear::micro
{
  namespace
  {
    std::string
    describe_status(const int status)
    {
      switch (status)
      {
      case UMFPACK_WARNING_singular_matrix:
        return "numerically singular matrix";
      case UMFPACK_ERROR_out_of_memory:
        return "out of memory";
      case UMFPACK_ERROR_invalid_matrix:
        return "invalid matrix";
      case UMFPACK_ERROR_different_pattern:
        return "pattern differs from the analysis";
      case UMFPACK_ERROR_ordering_failed:
        return "ordering failed";
      default:
        return "status " + std::to_string(status);
      }
    }

    class UmfpackFactorization : public Factorization
    {
    public:
      explicit UmfpackFactorization(const bool backend_scaling)
      {
        umfpack_di_defaults(control);
        control[UMFPACK_SCALE] = backend_scaling ? UMFPACK_SCALE_SUM // UMFPACK's default
                                                 : UMFPACK_SCALE_NONE;
      }

      ~UmfpackFactorization() override
      {
        free_factors();
      }

      UmfpackFactorization(const UmfpackFactorization &) = delete;
      UmfpackFactorization &
      operator=(const UmfpackFactorization &) = delete;

      void
      analyse(const SparseMatrixCSC &matrix) override
      {
        free_factors();
        const int n      = static_cast<int>(matrix.rows());
        const int status = umfpack_di_symbolic(n,
                                               n,
                                               matrix.outerIndexPtr(),
                                               matrix.innerIndexPtr(),
                                               matrix.valuePtr(),
                                               &symbolic,
                                               control,
                                               info);
        if (status != UMFPACK_OK)
          {
            symbolic = nullptr;
            throw SolverError("UMFPACK analysis failed: " + describe_status(status));
          }
      }

      void
      factorize(const SparseMatrixCSC &matrix) override
      {
        if (numeric != nullptr)
          umfpack_di_free_numeric(&numeric);
        const int status = umfpack_di_numeric(matrix.outerIndexPtr(),
                                              matrix.innerIndexPtr(),
                                              matrix.valuePtr(),
                                              symbolic,
                                              &numeric,
                                              control,
                                              info);
        if (status == UMFPACK_OK || status == UMFPACK_WARNING_determinant_underflow ||
            status == UMFPACK_WARNING_determinant_overflow)
          return;
        std::string message = "UMFPACK factorization failed: " + describe_status(status);
        unsigned    unknown = SolverError::invalid_unknown;
        if (status == UMFPACK_WARNING_singular_matrix)
          {
            unknown = first_zero_pivot(static_cast<int>(matrix.cols()));
            if (unknown != SolverError::invalid_unknown)
              message += ", first zero pivot at unknown " + std::to_string(unknown);
          }
        if (numeric != nullptr)
          umfpack_di_free_numeric(&numeric);
        throw SolverError(message, unknown);
      }

      void
      solve(const SparseMatrixCSC &matrix, Eigen::VectorXd &rhs) override
      {
        solution.resize(rhs.size());
        const int status = umfpack_di_solve(UMFPACK_A,
                                            matrix.outerIndexPtr(),
                                            matrix.innerIndexPtr(),
                                            matrix.valuePtr(),
                                            solution.data(),
                                            rhs.data(),
                                            numeric,
                                            control,
                                            info);
        if (status != UMFPACK_OK && status != UMFPACK_WARNING_singular_matrix)
          throw SolverError("UMFPACK solve failed: " + describe_status(status));
        rhs.swap(solution);
      }

    private:
      /** Original column of the first zero diagonal entry of U (or invalid_unknown). */
      unsigned
      first_zero_pivot(const int n) const
      {
        std::vector<int>    column_permutation(n);
        std::vector<double> diagonal(n);
        int                 do_reciprocal = 0;
        const int           status        = umfpack_di_get_numeric(nullptr,
                                                    nullptr,
                                                    nullptr,
                                                    nullptr,
                                                    nullptr,
                                                    nullptr,
                                                    nullptr,
                                                    column_permutation.data(),
                                                    diagonal.data(),
                                                    &do_reciprocal,
                                                    nullptr,
                                                    numeric);
        if (status != UMFPACK_OK)
          return SolverError::invalid_unknown;
        for (int k = 0; k < n; ++k)
          if (diagonal[k] == 0)
            return static_cast<unsigned>(column_permutation[k]);
        return SolverError::invalid_unknown;
      }

      void
      free_factors()
      {
        if (numeric != nullptr)
          umfpack_di_free_numeric(&numeric);
        if (symbolic != nullptr)
          umfpack_di_free_symbolic(&symbolic);
      }

      double          control[UMFPACK_CONTROL];
      double          info[UMFPACK_INFO];
      void           *symbolic = nullptr;
      void           *numeric  = nullptr;
      Eigen::VectorXd solution;
    };
  } // namespace

  std::unique_ptr<Factorization>
  make_umfpack_factorization(const bool backend_scaling)
  {
    return std::make_unique<UmfpackFactorization>(backend_scaling);
  }
} // namespace hottear::micro
