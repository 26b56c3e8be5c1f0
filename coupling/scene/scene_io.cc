#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <coupling/scene/scene_io.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    /** Collapses runs of white space (deal.II wraps its messages). */
    std::string
    one_line(const std::string &text)
    {
      std::string out;
      bool space = false;
      for (const char c : text)
        if (c == ' ' || c == '\n' || c == '\t')
          space = !out.empty();
        else
        {
          if (space)
            out += ' ';
          out += c;
          space = false;
        }
      return out;
    }

    void
    apply_overrides(dealii::ParameterHandler &prm, const CommandLine &command_line)
    {
      for (const auto &[path, value] : command_line.overrides)
      {
        std::vector<std::string> parts;
        std::stringstream s(path);
        std::string part;
        while (std::getline(s, part, '/'))
          parts.push_back(part);
        if (parts.empty() || parts.back().empty())
          throw SceneError("--set \"" + path + "=" + value +
                           "\": expected \"Section/Entry=value\".");
        unsigned depth = 0;
        try
        {
          for (std::size_t k = 0; k + 1 < parts.size(); ++k, ++depth)
            prm.enter_subsection(parts[k]);
          prm.set(parts.back(), value);
        }
        catch (const std::exception &e)
        {
          for (; depth > 0; --depth)
            prm.leave_subsection();
          throw SceneError("--set \"" + path + "=" + value + "\": " + deal_ii_message(e));
        }
        for (; depth > 0; --depth)
          prm.leave_subsection();
      }
      if (!command_line.output_directory.empty())
        prm.set("Output directory", command_line.output_directory);
    }
  } // namespace

  std::string
  deal_ii_message(const std::exception &e)
  {
    const std::string text   = e.what();
    const std::string marker = "Additional information:";
    const auto at            = text.find(marker);
    if (at == std::string::npos)
      return text; // one of ours: already a complete message
    std::string message = one_line(text.substr(at + marker.size()));
    // deal.II appends a stack trace after the message.
    const auto trace = message.find(" Stacktrace:");
    if (trace != std::string::npos)
      message.erase(trace);
    const auto dashes = message.find(" --------");
    if (dashes != std::string::npos)
      message.erase(dashes);
    // deal.II writes "Line <3> of file <x.prm>"; drop the brackets.
    std::string clean;
    for (const char c : message)
      if (c != '<' && c != '>')
        clean += c;
    return clean;
  }

  CommandLine
  parse_command_line(const std::string &command,
                     const std::vector<std::string> &arguments,
                     const bool scene_optional)
  {
    CommandLine result;
    result.command = command;
    for (std::size_t k = 0; k < arguments.size(); ++k)
    {
      const std::string &a = arguments[k];
      const auto value     = [&](const std::string &option)
      {
        if (k + 1 >= arguments.size())
          throw SceneError("hottear " + command + ": " + option + " needs a value.");
        return arguments[++k];
      };
      if (a == "--set")
      {
        const std::string assignment = value(a);
        const auto eq                = assignment.find('=');
        if (eq == std::string::npos)
          throw SceneError("--set \"" + assignment + "\": expected \"Section/Entry=value\".");
        auto trim = [](std::string s)
        {
          const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
          return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
        };
        result.overrides.emplace_back(trim(assignment.substr(0, eq)),
                                      trim(assignment.substr(eq + 1)));
      }
      else if (a == "--output")
        result.output_directory = value(a);
      else if (a == "--print-parameters")
        result.print_parameters = true;
      else if (a == "--validate")
        result.validate = true;
      else if (a == "--markdown")
        result.markdown = true;
      else if (a == "--verbose" || a == "-v")
        result.verbose = true;
      else if (!a.empty() && a[0] == '-')
        throw SceneError("hottear " + command + ": unknown option '" + a + "'.\n" +
                         common_options_help());
      else if (result.scene_file.empty())
        result.scene_file = a;
      else
        throw SceneError("hottear " + command + ": more than one scene file ('" +
                         result.scene_file + "', '" + a + "').");
    }
    if (result.scene_file.empty() && !scene_optional && !result.print_parameters)
      throw SceneError("hottear " + command + ": no scene file given.\n" + common_options_help());
    return result;
  }

  std::string
  common_options_help()
  {
    return "Options:\n"
           "  --set \"Section/Entry=value\"  override a scene entry (repeatable)\n"
           "  --output DIR                 write results to DIR (overrides 'Output directory')\n"
           "  --print-parameters           list every entry with default, range and units\n"
           "  --markdown                   with --print-parameters: as Markdown tables\n"
           "  --validate                   check the scene and exit without running\n"
           "  --verbose                    timers per phase\n";
  }

  void
  read_scene(dealii::ParameterHandler &prm, const CommandLine &command_line)
  {
    const std::string &file = command_line.scene_file;
    std::ifstream in(file);
    if (!in)
      throw SceneError("Scene file '" + file + "' cannot be opened for reading.");
    const bool json = file.size() > 5 && file.substr(file.size() - 5) == ".json";
    try
    {
      if (json)
        prm.parse_input_from_json(in, false);
      else
        prm.parse_input(in, file, "", false);
    }
    catch (const std::exception &e)
    {
      std::string message = deal_ii_message(e);
      if (message.find(file) == std::string::npos)
        message = "Scene file '" + file + "': " + message;
      throw SceneError(message);
    }
    apply_overrides(prm, command_line);
  }

  void
  read_scene_text(dealii::ParameterHandler &prm,
                  const std::string &text,
                  const std::string &origin,
                  const CommandLine &command_line)
  {
    try
    {
      std::istringstream in(text);
      prm.parse_input(in, origin, "", false);
    }
    catch (const std::exception &e)
    {
      throw SceneError(deal_ii_message(e));
    }
    apply_overrides(prm, command_line);
  }

  namespace
  {
    using Tree = boost::property_tree::ptree;

    /** Declaration order of an entry or subsection: the lowest pattern index inside it. */
    int
    declaration_index(const Tree &node)
    {
      if (const auto pattern = node.get_optional<int>("pattern"))
        return *pattern;
      int lowest = std::numeric_limits<int>::max();
      for (const auto &child : node)
        lowest = std::min(lowest, declaration_index(child.second));
      return lowest;
    }

    /** A '|' would end a Markdown table cell. */
    std::string
    escape_bars(const std::string &text)
    {
      std::string out;
      for (const char c : text)
        out += c == '|' ? std::string("\\|") : std::string(1, c);
      return out;
    }

    void
    print_tree(const Tree &node, const std::string &path, const bool markdown, std::ostream &out)
    {
      std::vector<std::pair<std::string, const Tree *>> children;
      for (const auto &child : node)
        children.emplace_back(child.first, &child.second);
      std::sort(children.begin(),
                children.end(),
                [](const auto &a, const auto &b)
                { return declaration_index(*a.second) < declaration_index(*b.second); });
      for (const auto &[name, child] : children)
      {
        if (child->get_optional<std::string>("default_value"))
        {
          const auto value   = child->get<std::string>("default_value");
          const auto doc     = child->get<std::string>("documentation");
          const auto allowed = child->get<std::string>("pattern_description");
          if (markdown)
            out << "| `" << name << "` | `" << (value.empty() ? " " : escape_bars(value)) << "` | "
                << escape_bars(allowed) << " | " << escape_bars(doc) << " |\n";
          else
            out << path << name << " = " << value << "\n      " << doc
                << "\n      allowed: " << allowed << "\n";
        }
        else
        {
          if (markdown)
            out << "\n## subsection " << path << name
                << "\n\n| entry | default | allowed | meaning (units) |\n|---|---|---|---|\n";
          else
            out << "\nsubsection " << path << name << "\n";
          print_tree(*child, path + name + "/", markdown, out);
        }
      }
    }
  } // namespace

  void
  print_parameters(const dealii::ParameterHandler &prm, std::ostream &out, const bool markdown)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::OutputStyle::JSON);
    Tree tree;
    boost::property_tree::read_json(json, tree);
    if (markdown)
      out << "| entry | default | allowed | meaning (units) |\n|---|---|---|---|\n";
    print_tree(tree, "", markdown, out);
  }

  std::string
  parameters_as_prm(const dealii::ParameterHandler &prm)
  {
    std::ostringstream out;
    prm.print_parameters(out,
                         dealii::ParameterHandler::OutputStyle::ShortPRM |
                             dealii::ParameterHandler::OutputStyle::KeepDeclarationOrder);
    return out.str();
  }
} // namespace hottear::coupling
