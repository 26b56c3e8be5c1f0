#pragma once

#include <deal.II/base/mpi.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace hottear::macro
{
  /**
   * One component's part of a checkpoint (the thermal model, its output
   * writer, later the mechanics and the RVEs): @p save writes this rank's
   * part to a binary stream, @p load reads it back (same order). Both are
   * called on every rank.
   */
  struct CheckpointComponent
  {
    /** File stem: the part of rank R is DIRECTORY/NAME.R.bin. */
    std::string name;
    std::function<void(std::ostream &out)> save;
    std::function<void(std::istream &in)> load;
  };

  /**
   * Writes a checkpoint at @p time into @p directory: every component's
   * NAME.RANK.bin on every rank into DIRECTORY.new, then (rank 0, after all
   * ranks finished) the manifest checkpoint.txt (time as exact hex float,
   * number of ranks, component names), then DIRECTORY.new replaces
   * DIRECTORY, so a checkpoint on disk is always complete. Collective; a
   * failure on any rank throws SolverError on every rank.
   */
  void
  write_checkpoint(const std::string &directory,
                   const double time,
                   const std::vector<CheckpointComponent> &components,
                   const MPI_Comm communicator);

  /**
   * Reads a checkpoint written by write_checkpoint() with the same component
   * names in the same order and the same number of ranks; returns its time.
   * Throws InputError naming the file and what does not match. Collective.
   */
  double
  read_checkpoint(const std::string &directory,
                  const std::vector<CheckpointComponent> &components,
                  const MPI_Comm communicator);
} // namespace hottear::macro
