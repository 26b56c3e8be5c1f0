#pragma once

#include <fstream>
#include <string>

namespace hottear::micro
{
  /**
   * An output file that appears under its name only when complete: writes
   * go to "NAME.partial" and commit() renames it. If commit() is never
   * reached (an exception, a crash) the partial file is removed, so no
   * half-written file can be mistaken for a result.
   */
  class AtomicFile
  {
  public:
    /** Opens NAME.partial; throws InputError naming the file if it cannot be written. */
    explicit AtomicFile(const std::string &file_name);
    ~AtomicFile();
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &
    operator=(const AtomicFile &) = delete;

    std::ofstream &
    stream()
    {
      return out;
    }

    /** Flushes, checks the stream and moves the file into place. */
    void
    commit();

  private:
    std::string final_name;
    std::string partial_name;
    std::ofstream out;
    bool committed = false;
  };
} // namespace hottear::micro
