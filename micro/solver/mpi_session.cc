#include <micro/solver/mpi_session.h>
#include <micro/solver/sparse_solver.h>

// Only the C bindings: Open MPI's mpi.h would otherwise pull in the C++
// bindings, which need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <string>

namespace hottear::micro
{
  namespace
  {
    /** MPI started by micro itself; finalized at exit (static destruction). */
    class MpiSession
    {
    public:
      MpiSession()
      {
        int initialized = 0;
        MPI_Initialized(&initialized);
        if (initialized)
          return;
        // Several RVEs may run MUMPS from different threads at once.
        int       provided = 0;
        const int status   = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
        if (status != MPI_SUCCESS)
          throw SolverError("MPI initialization for MUMPS failed: MPI_Init_thread returned " +
                            std::to_string(status));
        owned = true;
      }

      ~MpiSession()
      {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (owned && !finalized)
          MPI_Finalize();
      }

      MpiSession(const MpiSession &) = delete;
      MpiSession &
      operator=(const MpiSession &) = delete;

    private:
      bool owned = false;
    };
  } // namespace

  void
  ensure_mpi_initialized()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized)
      throw SolverError("MUMPS needs MPI, but MPI has already been finalized; create MUMPS "
                        "solvers before MPI_Finalize (or use the klu or umfpack backend)");
    // Constructed once, thread-safely, on the first MUMPS solver; destroyed
    // after every solver constructed before the end of main.
    static const MpiSession session;
  }
} // namespace hottear::micro
