#include <micro/base/exceptions.h>
#include <micro/output/atomic_file.h>

#include <cstdio>

namespace hottear::micro
{
  AtomicFile::AtomicFile(const std::string &file_name)
      : final_name(file_name), partial_name(file_name + ".partial"), out(partial_name)
  {
    if (!out)
      throw InputError("Output file '" + final_name +
                       "' cannot be written (is the directory "
                       "there and writable?).");
    out.precision(12);
  }

  AtomicFile::~AtomicFile()
  {
    if (!committed)
    {
      out.close();
      std::remove(partial_name.c_str());
    }
  }

  void
  AtomicFile::commit()
  {
    out.flush();
    const bool good = static_cast<bool>(out);
    out.close();
    if (!good || std::rename(partial_name.c_str(), final_name.c_str()) != 0)
    {
      std::remove(partial_name.c_str());
      throw InputError("Output file '" + final_name + "' could not be completed (disk full?).");
    }
    committed = true;
  }
} // namespace hottear::micro
