#include <macro/base/exceptions.h>
#include <macro/output/checkpoint.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace hottear::macro
{
  namespace
  {
    std::string
    part_path(const std::string &directory, const std::string &name, const unsigned int rank)
    {
      return directory + "/" + name + "." + std::to_string(rank) + ".bin";
    }

    /** Throws on every rank if @p ok is false on any, with rank 0's or the first failing message. */
    void
    agree(const bool ok, const std::string &message, const MPI_Comm communicator)
    {
      const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(communicator);
      const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
      const unsigned int first_failing =
          dealii::Utilities::MPI::min(ok ? n_ranks : rank, communicator);
      if (first_failing == n_ranks)
        return;
      // The failing rank's message, on every rank.
      std::vector<char> text(message.begin(), message.end());
      unsigned long size = text.size();
      MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, first_failing, communicator);
      text.resize(size);
      MPI_Bcast(text.data(), size, MPI_CHAR, first_failing, communicator);
      throw SolverError(std::string(text.begin(), text.end()));
    }
  } // namespace

  void
  write_checkpoint(const std::string &directory,
                   const double time,
                   const std::vector<CheckpointComponent> &components,
                   const MPI_Comm communicator)
  {
    namespace fs               = std::filesystem;
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
    const std::string staging  = directory + ".new";
    std::string error;
    if (rank == 0)
    {
      std::error_code ec;
      fs::remove_all(staging, ec);
      fs::create_directories(staging, ec);
      if (ec)
        error = "cannot create the checkpoint directory " + staging + ": " + ec.message();
    }
    agree(error.empty(), error, communicator);
    for (const auto &component : components)
    {
      const std::string path = part_path(staging, component.name, rank);
      std::ofstream out(path, std::ios::binary);
      if (out)
        component.save(out);
      out.close();
      if (!out)
        error = "cannot write the checkpoint file " + path;
      agree(error.empty(), error, communicator);
    }
    if (rank == 0)
    {
      const std::string manifest = staging + "/checkpoint.txt";
      std::ofstream out(manifest);
      out << "hottear checkpoint\ntime " << std::hexfloat << time << std::defaultfloat
          << "\nranks " << n_ranks << "\ncomponents";
      for (const auto &component : components)
        out << ' ' << component.name;
      out << '\n';
      out.close();
      std::error_code ec;
      if (!out)
        error = "cannot write the checkpoint file " + manifest;
      else
      {
        fs::remove_all(directory, ec);
        fs::rename(staging, directory, ec);
        if (ec)
          error = "cannot move the checkpoint " + staging + " to " + directory + ": " +
                  ec.message();
      }
    }
    agree(error.empty(), error, communicator);
  }

  double
  read_checkpoint(const std::string &directory,
                  const std::vector<CheckpointComponent> &components,
                  const MPI_Comm communicator)
  {
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
    const std::string manifest = directory + "/checkpoint.txt";
    std::ifstream in(manifest);
    std::string line, word;
    double time            = 0.;
    unsigned int ranks     = 0;
    std::string names;
    std::getline(in, line);
    if (!in || line != "hottear checkpoint")
      throw InputError("Checkpoint: " + manifest + " is missing or not a hottear checkpoint");
    while (in >> word)
      if (word == "time")
      {
        std::string value;
        in >> value;
        time = std::strtod(value.c_str(), nullptr);
      }
      else if (word == "ranks")
        in >> ranks;
      else if (word == "components")
        std::getline(in, names);
    if (ranks != n_ranks)
      throw InputError("Checkpoint: " + manifest + " was written by " + std::to_string(ranks) +
                       " ranks; resume it on the same number of ranks (this run has " +
                       std::to_string(n_ranks) + ")");
    std::string expected;
    for (const auto &component : components)
      expected += " " + component.name;
    if (names != expected)
      throw InputError("Checkpoint: " + manifest + " holds the components" + names +
                       ", this run needs" + expected);
    for (const auto &component : components)
    {
      const std::string path = part_path(directory, component.name, rank);
      std::ifstream part(path, std::ios::binary);
      std::string error;
      if (!part)
        error = "Checkpoint: cannot read " + path;
      else
        try
        {
          component.load(part);
        }
        catch (const std::exception &e)
        {
          error = "Checkpoint: " + path + ": " + e.what();
        }
      agree(error.empty(), error, communicator);
    }
    return time;
  }
} // namespace hottear::macro
