#include <deal.II/base/parameter_handler.h>

#include <micro/base/format.h>

#include <coupling/rve/rve_scene.h>
#include <coupling/scene/scene_io.h>

namespace hottear::coupling
{
  namespace
  {
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::FileName;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    using micro::format_number;
  } // namespace

  void
  declare_rve_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Output directory",
                      "rve-output",
                      dealii::Patterns::Anything(),
                      "Directory for every file of the run (created if missing).");

    prm.enter_subsection("Microstructure");
    prm.declare_entry("Number of grains",
                      "200",
                      Integer(1),
                      "Number N of grains (random nuclei). Unused with a nuclei file.");
    prm.declare_entry("Mean grain diameter",
                      "100e-6",
                      Double(0),
                      "Mean grain diameter D_av in m (> 0); the square box edge L_V follows "
                      "from L_V^2 = N pi D_av^2 / 4.");
    prm.declare_entry("Minimum separation",
                      "0.3",
                      Double(0, 1),
                      "Hard-core minimum distance between random nuclei, as a fraction of "
                      "D_av, in [0, 1).");
    prm.declare_entry("Seed",
                      "1",
                      Integer(0),
                      "Seed of the random nuclei and grain orientations; the same seed gives the "
                      "same RVE bit for bit.");
    prm.declare_entry("Nuclei file",
                      "",
                      dealii::Patterns::Anything(),
                      "CSV file of nucleus positions x,y in m (one per line, optional header), "
                      "relative to the scene file. "
                      "When set, Box width and Box height are required.");
    prm.declare_entry("Box width",
                      "0",
                      Double(0),
                      "Box width in m for a nuclei file (the box is [0, width] x [0, height]).");
    prm.declare_entry("Box height", "0", Double(0), "Box height in m for a nuclei file.");
    prm.declare_entry("Boundary",
                      "box",
                      Selection("box|periodic"),
                      "box: cells clipped to the box sides; periodic: opposite sides identified "
                      "(square box).");
    prm.declare_entry("Edge tolerance",
                      "1e-9",
                      Double(0, 1e-2),
                      "Voronoi edges shorter than this fraction of the nucleus spacing are "
                      "contracted (co-circular nuclei share one vertex).");
    prm.leave_subsection();

    prm.enter_subsection("Solidification");
    prm.declare_entry("Model",
                      "uniform",
                      Selection("uniform"),
                      "uniform: every elementary triangle at the same solid fraction.");
    prm.declare_entry("Solid fraction",
                      "0.92",
                      Double(0, 1),
                      "Solid fraction g of every triangle (uniform model), in (0, 1).");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Pictures",
                      "true",
                      Bool(),
                      "Write rve.svg (and rve.png when rsvg-convert "
                      "is installed) and rve.vtu.");
    prm.declare_entry("Label grains", "false", Bool(), "Number the grains in rve.svg.");
    prm.leave_subsection();
  }

  RveScene
  parse_rve_scene(dealii::ParameterHandler &prm, const std::string &scene)
  {
    const auto fail = [&](const std::string &message)
    { throw SceneError("Scene '" + scene + "': " + message); };
    RveScene result;
    result.output_directory = prm.get("Output directory");
    if (result.output_directory.empty())
      fail("Output directory is empty; name a directory.");

    prm.enter_subsection("Microstructure");
    result.random_nuclei.n_grains            = prm.get_integer("Number of grains");
    result.random_nuclei.mean_grain_diameter = prm.get_double("Mean grain diameter");
    result.random_nuclei.minimum_separation  = prm.get_double("Minimum separation");
    result.random_nuclei.seed                = prm.get_integer("Seed");
    result.nuclei_file                       = prm.get("Nuclei file");
    result.box.width                         = prm.get_double("Box width");
    result.box.height                        = prm.get_double("Box height");
    result.boundary = prm.get("Boundary") == "periodic" ? micro::BoundaryKind::periodic
                                                        : micro::BoundaryKind::box;
    result.tessellation.edge_tolerance = prm.get_double("Edge tolerance");
    prm.leave_subsection();

    prm.enter_subsection("Solidification");
    result.model          = prm.get("Model");
    result.solid_fraction = prm.get_double("Solid fraction");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    result.pictures     = prm.get_bool("Pictures");
    result.label_grains = prm.get_bool("Label grains");
    prm.leave_subsection();

    // Checks that a pattern cannot express, each naming its entries.
    if (!(result.random_nuclei.mean_grain_diameter > 0))
      fail("Microstructure/Mean grain diameter = " +
           format_number(result.random_nuclei.mean_grain_diameter) +
           ": it must be a positive length (m).");
    if (result.random_nuclei.minimum_separation >= 1)
      fail("Microstructure/Minimum separation = " +
           format_number(result.random_nuclei.minimum_separation) + ": it must lie in [0, 1).");
    if (!(result.solid_fraction > 0 && result.solid_fraction < 1))
      fail("Solidification/Solid fraction = " + format_number(result.solid_fraction) +
           ": it must lie in (0, 1).");
    if (!result.nuclei_file.empty() && !(result.box.width > 0 && result.box.height > 0))
      fail("Microstructure/Nuclei file = " + result.nuclei_file +
           " needs Microstructure/Box width and Microstructure/Box height (> 0, m); they are " +
           format_number(result.box.width) + " and " + format_number(result.box.height) + ".");
    if (result.nuclei_file.empty() && (result.box.width > 0 || result.box.height > 0))
      fail("Microstructure/Box width and Box height are set but Microstructure/Nuclei file is "
           "not: random nuclei take their box from Number of grains and Mean grain diameter.");
    return result;
  }

  micro::Nuclei
  make_nuclei(const RveScene &scene)
  {
    if (scene.nuclei_file.empty())
      return micro::generate_random_nuclei(scene.random_nuclei);
    return micro::read_nuclei_csv(scene.nuclei_file, scene.box, scene.random_nuclei.seed);
  }
} // namespace hottear::coupling
