#pragma once

// Private to micro/solver: MPI for MUMPS in programs that do not use MPI
// themselves (the micro tests, standalone RVE runs).

namespace hottear::micro
{
  /**
   * Makes sure MPI is initialized before MUMPS is used. If the program has
   * not initialized MPI, this does it once (MPI_Init_thread without
   * arguments, singleton mode, MPI_THREAD_MULTIPLE requested) and finalizes
   * it at exit, unless the program finalized it first. A program that uses
   * MPI itself must initialize it before the first MUMPS solver is created.
   * Throws SolverError if MPI has already been finalized or cannot start.
   */
  void
  ensure_mpi_initialized();
} // namespace hottear::micro
