// MUMPS 5.5 backend of SparseSolver: the MPI build of libdmumps, one process
// on MPI_COMM_SELF. Never link libmumps-seq: deal.II's PETSc loads the MPI
// libdmumps and both define the same symbols.

#include <micro/solver/factorization.h>
#include <micro/solver/mpi_session.h>

#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <dmumps_c.h>
#include <mpi.h>

#include <algorithm>
#include <string>
#include <vector>

namespace hottear::micro
{
  namespace
  {
    // MUMPS control and information arrays are documented 1-based.
    constexpr int
    index(const int documented)
    {
      return documented - 1;
    }

    constexpr int job_initialize = -1, job_terminate = -2, job_analyse = 1, job_factorize = 2,
                  job_solve = 3;

    /** What an INFOG(1) error code means (MUMPS 5.5 user guide, section 8). */
    std::string
    describe_error(const int code)
    {
      switch (code)
      {
      case -5:
      case -7:
      case -13:
        return "memory allocation failed";
      case -6:
        return "structurally singular matrix";
      case -8:
        return "integer workspace too small";
      case -9:
        return "real workspace too small";
      case -10:
        return "numerically singular matrix";
      case -11:
      case -12:
        return "workspace too small for the solve";
      case -16:
        return "invalid N";
      case -17:
      case -20:
      case -21:
      case -22:
        return "invalid input arrays";
      case -19:
        return "ICNTL(23) memory limit too small";
      default:
        return "see the MUMPS user guide";
      }
    }

    class MumpsFactorization : public Factorization
    {
    public:
      MumpsFactorization(const MatrixSymmetry symmetry, const bool backend_scaling)
          : symmetric(symmetry == MatrixSymmetry::symmetric_indefinite)
      {
        ensure_mpi_initialized();
        id.sym          = symmetric ? 2 : 0;
        id.par          = 1;
        id.comm_fortran = static_cast<MUMPS_INT>(MPI_Comm_c2f(MPI_COMM_SELF));
        call(job_initialize, "initialization");

        id.icntl[index(1)]  = -1;                       // error messages
        id.icntl[index(2)]  = -1;                       // diagnostics and warnings
        id.icntl[index(3)]  = -1;                       // global information
        id.icntl[index(4)]  = 0;                        // print level
        id.icntl[index(5)]  = 0;                        // assembled matrix
        id.icntl[index(18)] = 0;                        // centralized on the host
        id.icntl[index(8)]  = backend_scaling ? 77 : 0; // automatic scaling or none
        id.icntl[index(24)] = 1; // null pivot detection: report singular matrices
        initialized         = true;
      }

      ~MumpsFactorization() override
      {
        // After MPI_Finalize MUMPS cannot free its instance; the memory goes at exit.
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (initialized && !finalized)
        {
          id.job = job_terminate;
          dmumps_c(&id);
        }
      }

      MumpsFactorization(const MumpsFactorization &) = delete;
      MumpsFactorization &
      operator=(const MumpsFactorization &) = delete;

      void
      analyse(const SparseMatrixCSC &matrix) override
      {
        const int n = static_cast<int>(matrix.rows());
        rows.clear();
        columns.clear();
        for (int j = 0; j < n; ++j)
          for (int k = matrix.outerIndexPtr()[j]; k < matrix.outerIndexPtr()[j + 1]; ++k)
          {
            const int i = matrix.innerIndexPtr()[k];
            // SYM = 2 takes one triangle; duplicates would be summed.
            if (symmetric && i < j)
              continue;
            rows.push_back(i + 1);
            columns.push_back(j + 1);
          }
        copy_values(matrix);

        id.n   = n;
        id.nnz = static_cast<MUMPS_INT8>(rows.size());
        id.nz  = static_cast<MUMPS_INT>(rows.size());
        id.irn = rows.data();
        id.jcn = columns.data();
        call(job_analyse, "analysis");
      }

      void
      factorize(const SparseMatrixCSC &matrix) override
      {
        copy_values(matrix);
        id.job = job_factorize;
        dmumps_c(&id);
        const int code = id.infog[index(1)];
        if (code == -8 || code == -9)
        {
          // The analysis underestimated the workspace (delayed pivots):
          // grow the relaxation and keep it for later factorizations.
          id.icntl[index(14)] = std::max(4 * id.icntl[index(14)], 80);
          id.job              = job_factorize;
          dmumps_c(&id);
        }
        check("factorization");
        const int n_null_pivots = id.infog[index(28)];
        if (n_null_pivots > 0)
        {
          throw SolverError(
              "MUMPS factorization failed: INFOG(28) = " + std::to_string(n_null_pivots) +
                  " null pivots (numerically singular matrix)" + first_null_pivot(),
              first_null_pivot_unknown());
        }
      }

      void
      solve(const SparseMatrixCSC &, Eigen::VectorXd &rhs) override
      {
        id.rhs  = rhs.data();
        id.nrhs = 1;
        id.lrhs = static_cast<MUMPS_INT>(rhs.size());
        call(job_solve, "solve");
        id.rhs = nullptr;
      }

      long
      delayed_pivots() const override
      {
        return id.infog[index(13)];
      }

      double
      memory_mib() const override
      {
        return id.infog[index(22)]; // MB effectively used by the factorization
      }

    private:
      void
      copy_values(const SparseMatrixCSC &matrix)
      {
        // Unsymmetric: MUMPS reads the matrix's own values (same order as
        // rows/columns). Symmetric: the lower triangle, column by column.
        if (!symmetric)
        {
          id.a = const_cast<double *>(matrix.valuePtr());
          return;
        }
        values.resize(rows.size());
        std::size_t e = 0;
        for (int j = 0; j < matrix.outerSize(); ++j)
          for (int k = matrix.outerIndexPtr()[j]; k < matrix.outerIndexPtr()[j + 1]; ++k)
            if (matrix.innerIndexPtr()[k] >= j)
              values[e++] = matrix.valuePtr()[k];
        id.a = values.data();
      }

      void
      call(const int job, const char *phase)
      {
        id.job = job;
        dmumps_c(&id);
        check(phase);
      }

      /** Throws if the last MUMPS call reported an error (INFOG(1) < 0). */
      void
      check(const char *phase) const
      {
        const int code = id.infog[index(1)];
        if (code >= 0)
          return;
        std::string message =
            std::string("MUMPS ") + phase + " failed: INFOG(1) = " + std::to_string(code) + " (" +
            describe_error(code) + "), INFO(2) = " + std::to_string(id.info[index(2)]);
        if (code == -8 || code == -9)
          message += ", even with ICNTL(14) = " + std::to_string(id.icntl[index(14)]);
        if (code == -10)
        {
          message += first_null_pivot();
          throw SolverError(message, first_null_pivot_unknown());
        }
        throw SolverError(message);
      }

      /** The first null pivot as an original, 0-based unknown (or invalid_unknown). */
      unsigned
      first_null_pivot_unknown() const
      {
        if (id.infog[index(28)] > 0 && id.pivnul_list != nullptr)
          return static_cast<unsigned>(id.pivnul_list[0] - 1);
        return SolverError::invalid_unknown;
      }

      std::string
      first_null_pivot() const
      {
        const unsigned unknown = first_null_pivot_unknown();
        if (unknown == SolverError::invalid_unknown)
          return "";
        return ", first null pivot at unknown " + std::to_string(unknown);
      }

      const bool symmetric;
      bool initialized = false;
      DMUMPS_STRUC_C id{};
      /** Pattern handed to MUMPS (1-based; lower triangle for SYM = 2). */
      std::vector<MUMPS_INT> rows, columns;
      /** Position in the caller's value array of each entry handed to MUMPS. */
      std::vector<double> values;
    };
  } // namespace

  std::unique_ptr<Factorization>
  make_mumps_factorization(const MatrixSymmetry symmetry, const bool backend_scaling)
  {
    return std::make_unique<MumpsFactorization>(symmetry, backend_scaling);
  }
} // namespace hottear::micro
