#pragma once

#include <string>
#include <vector>

namespace hottear::coupling
{
  /**
   * The output directory of one run. Created (with parents) and checked for
   * writing up front, so a bad directory fails before any computation. Files
   * the run writes are registered; if the run ends without commit() (an
   * error), they are removed again, so a failed run leaves nothing that
   * looks like a result.
   */
  class OutputDirectory
  {
  public:
    /** Throws SceneError naming @p entry (e.g. "Output directory") if @p path cannot be used. */
    OutputDirectory(const std::string &path, const std::string &entry = "Output directory");
    ~OutputDirectory();
    OutputDirectory(const OutputDirectory &) = delete;
    OutputDirectory &
    operator=(const OutputDirectory &) = delete;

    /** Full path of @p file_name inside the directory, registered as written by this run. */
    std::string
    file(const std::string &file_name);

    /**
     * A resumed run (hottear cast --resume) continues files of an earlier
     * run: those that exist when registered are kept even if this run fails
     * (a refused resume must not delete the earlier run's results); files it
     * creates are still removed.
     */
    void
    keep_existing_files()
    {
      keep_existing = true;
    }

    /** Keeps every registered file. */
    void
    commit()
    {
      committed = true;
    }

    const std::string &
    path() const
    {
      return directory;
    }

    /** Names of the files registered so far, in order. */
    const std::vector<std::string> &
    files() const
    {
      return written;
    }

  private:
    std::string directory;
    std::vector<std::string> written;
    /** Per registered file: remove it if the run fails. */
    std::vector<char> remove_on_failure;
    bool committed     = false;
    bool keep_existing = false;
  };
} // namespace hottear::coupling
