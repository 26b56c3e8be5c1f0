// hottear: command-line front door of the hot-tearing component.

#include <coupling/driver/commands.h>
#include <coupling/scene/scene_io.h>

#include <iostream>

namespace
{
  void
  print_usage(std::ostream &out)
  {
    out << "usage: hottear <command> [SCENE] [options]\n"
           "commands:\n"
           "  rve SCENE.prm    standalone RVE: microstructure, solid state, pictures, results\n"
           "  cast SCENE.prm   casting model (macro thermal history)\n"
           "  demo             the main job on an embedded default scene\n"
           "  help             this text\n"
        << hottear::coupling::common_options_help();
  }
} // namespace

int
main(int argc, char **argv)
{
  using namespace hottear;
  if (argc < 2)
  {
    print_usage(std::cerr);
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> arguments(argv + 2, argv + argc);
  try
  {
    if (command == "rve")
      return coupling::run_rve(arguments);
    if (command == "cast")
      return coupling::run_cast(arguments);
    if (command == "demo")
      return coupling::run_demo(arguments);
    if (command == "help" || command == "--help" || command == "-h")
    {
      print_usage(std::cout);
      return 0;
    }
    std::cerr << "hottear: unknown command '" << command << "'.\n";
    print_usage(std::cerr);
    return 2;
  }
  catch (const std::exception &e)
  {
    // Scene, input and tessellation errors carry their own message;
    // deal.II's are reduced to their "Additional information".
    std::cerr << "hottear " << command << ": error: " << coupling::deal_ii_message(e) << "\n";
  }
  return 1;
}
