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
    bool committed = false;
  };
} // namespace hottear::coupling
