#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace hottear::coupling
{
  /**
   * A scene, a command line or an output directory the user must fix. The
   * message names the entry (Section/Entry) and the file.
   */
  class SceneError : public std::runtime_error
  {
  public:
    explicit SceneError(const std::string &message) : std::runtime_error(message) {}
  };

  /** What a `hottear <command>` invocation asked for. */
  struct CommandLine
  {
    /** The command ("rve", "cast", ...). */
    std::string command;
    /** Scene file (.prm or .json); empty when the command runs an embedded scene. */
    std::string scene_file;
    /** --set "Section/Entry=value" overrides, applied after the file, in order. */
    std::vector<std::pair<std::string, std::string>> overrides;
    /** --output DIR: replaces the scene's "Output directory". */
    std::string output_directory;
    bool print_parameters = false;
    /** --markdown: --print-parameters writes Markdown tables (docs/scenes.md). */
    bool markdown = false;
    bool validate = false;
    bool verbose  = false;
  };

  /**
   * Parses `SCENE [--set "Section/Entry=value"]... [--output DIR]
   * [--print-parameters] [--validate] [--verbose]` (the arguments after the
   * command name). A scene file is required unless @p scene_optional or
   * --print-parameters is given. Throws SceneError for unknown options.
   */
  CommandLine
  parse_command_line(const std::string &command,
                     const std::vector<std::string> &arguments,
                     bool scene_optional = false);

  /** Usage text of the options shared by every command. */
  std::string
  common_options_help();

  /**
   * Reads the scene file of @p command_line into @p prm (all entries must
   * have been declared), then applies the --set overrides and --output.
   * Unknown entries, malformed lines and values outside their pattern throw
   * SceneError naming the entry and the file (or "--set").
   */
  void
  read_scene(dealii::ParameterHandler &prm, const CommandLine &command_line);

  /** Same, from an embedded scene text (@p origin names it in messages). */
  void
  read_scene_text(dealii::ParameterHandler &prm,
                  const std::string &text,
                  const std::string &origin,
                  const CommandLine &command_line);

  /** Every entry with its default, allowed values and documentation (units). */
  void
  print_parameters(const dealii::ParameterHandler &prm, std::ostream &out, bool markdown = false);

  /** The scene as it was used, in .prm form (for parameters_used.prm). */
  std::string
  parameters_as_prm(const dealii::ParameterHandler &prm);

  /**
   * Runs @p f and turns deal.II exceptions (ParameterHandler's pattern
   * errors) into SceneError with only their "Additional information" text.
   */
  std::string
  deal_ii_message(const std::exception &e);
} // namespace hottear::coupling
