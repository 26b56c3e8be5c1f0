#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hottear::micro
{
  /** Which sparse direct solver factorizes the RVE system. */
  enum class SolverBackend
  {
    /** KLU below SolverSettings::automatic_threshold unknowns, MUMPS above. */
    automatic,
    /** MUMPS 5.5 (MPI build, one process on MPI_COMM_SELF). */
    mumps,
    /** SuiteSparse KLU (left-looking, good for small circuit-like systems). */
    klu,
    /** SuiteSparse UMFPACK (multifrontal, unsymmetric). */
    umfpack
  };

  /** How the matrix handed to SparseSolver is to be treated. */
  enum class MatrixSymmetry
  {
    /** Symmetric indefinite: LDL^T (MUMPS SYM = 2); LU backends use the full matrix. */
    symmetric_indefinite,
    /** General: LU (MUMPS SYM = 0). */
    unsymmetric
  };

  struct SolverSettings
  {
    SolverBackend backend   = SolverBackend::automatic;
    MatrixSymmetry symmetry = MatrixSymmetry::symmetric_indefinite;
    /** Let the backend scale the matrix too (MUMPS ICNTL(8) = 77, KLU/UMFPACK scaling). */
    bool backend_scaling = true;
    /**
     * Number of unknowns from which `automatic` picks MUMPS instead of KLU.
     * Measured with bench_solver on RVE-shaped saddle-point systems: a KLU
     * refactorization and solve cost about as much as MUMPS's at 1000
     * unknowns, MUMPS SYM = 2 is 1.4x faster at 2000 and 3x at 10^4;
     * KLU's solves are 5-7x cheaper, which matters when one factorization
     * serves several load cases.
     */
    unsigned automatic_threshold = 2000;
  };

  /** Cumulative counters and timings of one SparseSolver (wall seconds). */
  struct SolverStatistics
  {
    /** Backend in use: "mumps", "klu", "umfpack" ("automatic" before the first factorize). */
    std::string backend;
    unsigned n_analyses          = 0;
    unsigned n_factorizations    = 0;
    unsigned n_solves            = 0;
    double analysis_seconds      = 0;
    double factorization_seconds = 0;
    double solve_seconds         = 0;
    /**
     * Normwise backward error of the last solve,
     * ||A x - b||_inf / (||A||_inf ||x||_inf + ||b||_inf).
     */
    double last_backward_error = 0;
    /** Largest backward error over all solves. */
    double max_backward_error = 0;
    /**
     * Componentwise (Oettli-Prager) backward error of the last solve,
     * max_i |A x - b|_i / (|A| |x| + |b|)_i over the rows where the
     * denominator is nonzero: unlike the normwise one it stays meaningful
     * when rows differ by many orders of magnitude (the unscaled RVE).
     */
    double last_componentwise_backward_error = 0;
    /** Largest componentwise backward error over all solves. */
    double max_componentwise_backward_error = 0;
    /** Delayed pivots of the last factorization (MUMPS INFOG(13); 0 for others). */
    long last_delayed_pivots = 0;
    /** Memory used by the last factorization, MB (MUMPS INFOG(22); 0 for backends that do not
     * report it). */
    double last_factorization_memory_mib = 0;
  };

  /**
   * The factorization failed (structurally or numerically singular matrix,
   * out of memory, backend error) or a solve produced a non-finite value.
   * unknown() is the index of an offending row/column when the backend
   * names one (a zero pivot), otherwise invalid_unknown.
   */
  class SolverError : public std::runtime_error
  {
  public:
    static constexpr unsigned invalid_unknown = static_cast<unsigned>(-1);

    SolverError(const std::string &message, unsigned unknown = invalid_unknown)
        : std::runtime_error(message), unknown_(unknown)
    {
    }

    unsigned
    unknown() const
    {
      return unknown_;
    }

  private:
    unsigned unknown_;
  };

  /**
   * A sparse direct solver for the (already scaled) RVE system. Keeps the
   * symbolic analysis while the sparsity pattern is unchanged and only
   * refactorizes; a new pattern triggers a new analysis.
   *
   * The matrix is passed complete (both triangles, compressed, column
   * major); for symmetric_indefinite it must be symmetric and MUMPS is
   * given its lower triangle.
   */
  class SparseSolver
  {
  public:
    explicit SparseSolver(const SolverSettings &settings = SolverSettings());
    ~SparseSolver();
    SparseSolver(const SparseSolver &) = delete;
    SparseSolver &
    operator=(const SparseSolver &) = delete;

    /**
     * Starts, before the caller allocates its large buffers, what the
     * backend chosen for systems of about @p expected_unknowns needs: MPI
     * for MUMPS. OpenMPI's singleton start forks a helper process, after
     * which every page the program had already written costs a
     * copy-on-write fault at its next write (measured: 50,000 faults,
     * 1.2 s, in the first step after the start at 200k grains). Optional:
     * the first factorize() starts it otherwise. Throws SolverError.
     */
    void
    prepare(unsigned expected_unknowns);

    /** Analyses (when the pattern changed) and factorizes @p matrix. Throws SolverError. */
    void
    factorize(const Eigen::SparseMatrix<double> &matrix);

    /**
     * The same without copying @p matrix when it is compressed: the caller
     * keeps it alive and unchanged until the last solve() with this
     * factorization (the solves use it for their backward errors). Saves
     * one copy of the matrix (0.7 GB at 10^6 grains).
     */
    void
    factorize_borrowed(const Eigen::SparseMatrix<double> &matrix);

    /**
     * Solves with the last factorization and records the backward error.
     * Throws SolverError if the result is not finite.
     */
    Eigen::VectorXd
    solve(const Eigen::VectorXd &rhs);

    /** The same into @p x, reusing its storage. */
    void
    solve(const Eigen::VectorXd &rhs, Eigen::VectorXd &x);

    const SolverStatistics &
    statistics() const;

    /**
     * Forgets the analysis and the pivot sequence: the next factorize()
     * analyses and pivots afresh, as a new solver would. The refactorization
     * of a time step reuses the pivots of the last pivoting factorization,
     * so its rounding depends on that history; a caller that must repeat a
     * computation bit for bit (StepEngine's restore, a loaded checkpoint)
     * forgets it at the same point both times.
     */
    void
    forget_factorization();

  private:
    class Implementation;
    std::unique_ptr<Implementation> implementation;
  };

  /** The backend `automatic` resolves to for @p n_unknowns under @p settings. */
  SolverBackend
  resolve_backend(const SolverSettings &settings, unsigned n_unknowns);

  /** "automatic", "mumps", "klu", "umfpack". */
  std::string
  to_string(SolverBackend backend);
} // namespace hottear::micro
