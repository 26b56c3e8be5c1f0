#include <coupling/scene/output_directory.h>
#include <coupling/scene/scene_io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace hottear::coupling
{
  OutputDirectory::OutputDirectory(const std::string &path, const std::string &entry)
      : directory(path.empty() ? "." : path)
  {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory))
      throw SceneError(entry + " = " + path + ": cannot create the directory (" +
                       (error ? error.message() : std::string("a file of that name exists")) +
                       ").");
    const std::string probe = directory + "/.hottear-write-test";
    {
      std::ofstream out(probe);
      if (!out)
        throw SceneError(entry + " = " + path + ": the directory is not writable.");
    }
    std::remove(probe.c_str());
  }

  OutputDirectory::~OutputDirectory()
  {
    if (!committed)
      for (const auto &name : written)
      {
        const std::string full = directory + "/" + name;
        std::remove(full.c_str());
        std::remove((full + ".partial").c_str());
      }
  }

  std::string
  OutputDirectory::file(const std::string &file_name)
  {
    written.push_back(file_name);
    return directory + "/" + file_name;
  }
} // namespace hottear::coupling
