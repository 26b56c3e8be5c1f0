#pragma once

// Private to micro/solver: the interface every sparse direct backend
// implements (one file per backend), used only by SparseSolver.

#include <micro/solver/sparse_solver.h>

#include <memory>

namespace hottear::micro
{
  /** Compressed, column-major matrix as SparseSolver hands it to a backend. */
  using SparseMatrixCSC = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /**
   * One sparse direct factorization package. SparseSolver calls analyse()
   * when the pattern is new, then factorize() for each set of values and
   * solve() for each right-hand side. The matrix passed is always square,
   * compressed and owned by SparseSolver, which keeps it alive and
   * unchanged from factorize() to the last solve() with that factorization.
   * Every failure is reported as a SolverError whose message starts with
   * the backend's name and the phase ("KLU factorization failed: ...").
   */
  class Factorization
  {
  public:
    virtual ~Factorization() = default;

    /** Symbolic analysis (ordering) of the pattern of @p matrix; drops any factorization. */
    virtual void
    analyse(const SparseMatrixCSC &matrix) = 0;

    /** Numeric factorization of @p matrix, which has the pattern last analysed. */
    virtual void
    factorize(const SparseMatrixCSC &matrix) = 0;

    /** Overwrites @p rhs with the solution of @p matrix x = rhs (the matrix last factorized). */
    virtual void
    solve(const SparseMatrixCSC &matrix, Eigen::VectorXd &rhs) = 0;

    /** Delayed pivots of the last factorization (0 for backends without delayed pivoting). */
    virtual long
    delayed_pivots() const
    {
      return 0;
    }

    /** Memory the backend's last factorization used, MiB (MUMPS INFOG(22); 0 where not reported).
     */
    virtual double
    memory_mib() const
    {
      return 0;
    }
  };

  /** MUMPS on MPI_COMM_SELF (initializes MPI if the program has not). */
  std::unique_ptr<Factorization>
  make_mumps_factorization(MatrixSymmetry symmetry, bool backend_scaling);

  /** SuiteSparse KLU; always factorizes the full matrix. */
  std::unique_ptr<Factorization>
  make_klu_factorization(bool backend_scaling);

  /** SuiteSparse UMFPACK; always factorizes the full matrix. */
  std::unique_ptr<Factorization>
  make_umfpack_factorization(bool backend_scaling);
} // namespace hottear::micro
