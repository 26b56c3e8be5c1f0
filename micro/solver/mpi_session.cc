#include <micro/solver/mpi_session.h>
#include <micro/solver/sparse_solver.h>

// Only the C bindings: Open MPI's mpi.h would otherwise pull in the C++
// bindings, which need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <string>

#if defined(__SANITIZE_ADDRESS__)
#  define HOTTEAR_LEAK_SANITIZER 1
#elif defined(__has_feature)
#  if __has_feature(address_sanitizer)
#    define HOTTEAR_LEAK_SANITIZER 1
#  endif
#endif
#ifdef HOTTEAR_LEAK_SANITIZER
#  include <sanitizer/lsan_interface.h>
#endif

namespace hottear::micro
{
  namespace
  {
    /**
     * Under LeakSanitizer (the ASan builds), allocations made inside
     * MPI_Init_thread and MPI_Finalize on this thread are not reported:
     * Open MPI 4.1 leaves some of them behind at finalize, in plugins it
     * has already unloaded (so a suppressions file cannot name them). A
     * no-op in other builds.
     */
    class IgnoreMpiInternalLeaks
    {
    public:
      IgnoreMpiInternalLeaks()
      {
#ifdef HOTTEAR_LEAK_SANITIZER
        __lsan_disable();
#endif
      }

      ~IgnoreMpiInternalLeaks()
      {
#ifdef HOTTEAR_LEAK_SANITIZER
        __lsan_enable();
#endif
      }

      IgnoreMpiInternalLeaks(const IgnoreMpiInternalLeaks &) = delete;
      IgnoreMpiInternalLeaks &
      operator=(const IgnoreMpiInternalLeaks &) = delete;
    };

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
        int                          provided = 0;
        const IgnoreMpiInternalLeaks ignore;
        const int status = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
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
          {
            const IgnoreMpiInternalLeaks ignore;
            MPI_Finalize();
          }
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
