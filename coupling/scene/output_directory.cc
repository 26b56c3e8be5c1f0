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
      for (std::size_t i = 0; i < written.size(); ++i)
      {
        if (!remove_on_failure[i])
          continue;
        const std::string full = directory + "/" + written[i];
        std::remove(full.c_str());
        std::remove((full + ".partial").c_str());
      }
  }

  std::string
  OutputDirectory::file(const std::string &file_name)
  {
    const std::string full = directory + "/" + file_name;
    written.push_back(file_name);
    remove_on_failure.push_back(!(keep_existing && std::filesystem::exists(full)));
    return full;
  }
} // namespace hottear::coupling
