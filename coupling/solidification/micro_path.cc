#include <deal.II/base/parameter_handler.h>

#include <macro/base/exceptions.h>
#include <micro/base/exceptions.h>
#include <micro/microstructure/nuclei.h>
#include <micro/solidification/rve_solidification.h>
#include <micro/tessellation/tessellation.h>

#include <coupling/solidification/micro_path.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    const std::string prefix = "Material/Solidification path = micro: ";

    std::string
    str(const double value)
    {
      std::ostringstream out;
      out.precision(12);
      out << value;
      return out.str();
    }
  } // namespace

  void
  MicroPathParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    const MicroPathParameters d;
    prm.enter_subsection("Micro path");
    prm.declare_entry(
        "Cooling rate",
        str(d.cooling_rate),
        Double(0),
        "Material/Solidification path = micro: -dT/dt (K/s, > 0) at which the RVE "
        "cools from the liquidus to the eutectic to give g_s(T); one path serves "
        "the whole casting, so use the casting's typical cooling rate through the "
        "freezing range (hottear cast prints the range it met at the end of the run)");
    prm.declare_entry("Solid diffusivity",
                      str(d.solid_diffusivity),
                      Double(0),
                      "Solute diffusivity in the solid D_s (m^2/s, >= 0; 0 = no back-diffusion, "
                      "the Scheil limit; default: micro's Al-Cu value, docs/solidification.md)");
    prm.declare_entry("Number of grains",
                      std::to_string(d.n_grains),
                      Integer(1, 100000),
                      "Grains of the random Voronoi RVE (box boundary) whose triangles give the "
                      "path");
    prm.declare_entry("Mean grain diameter",
                      str(d.mean_grain_diameter),
                      Double(0),
                      "Mean grain diameter D_av of the RVE (m, > 0); back-diffusion depends on it");
    prm.declare_entry("Seed",
                      std::to_string(d.seed),
                      Integer(0),
                      "Seed of the RVE's random nuclei and grain orientations");
    prm.declare_entry("Temperature step",
                      str(d.temperature_step),
                      Double(0),
                      "Temperature between the rows of the path table (K, > 0 and at most "
                      "Material/Eutectic interval); micro sub-steps within it");
    prm.declare_entry("Grid cells",
                      std::to_string(d.grid_cells),
                      Integer(2, 1000),
                      "Finite volumes of each triangle's solid for back-diffusion (>= 2)");
    prm.leave_subsection();
  }

  void
  MicroPathParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Micro path");
    cooling_rate        = prm.get_double("Cooling rate");
    solid_diffusivity   = prm.get_double("Solid diffusivity");
    n_grains            = prm.get_integer("Number of grains");
    mean_grain_diameter = prm.get_double("Mean grain diameter");
    seed                = prm.get_integer("Seed");
    temperature_step    = prm.get_double("Temperature step");
    grid_cells          = prm.get_integer("Grid cells");
    prm.leave_subsection();
  }

  void
  check_micro_path(const macro::ThermalParameters::Material &material,
                   const MicroPathParameters &parameters)
  {
    macro::check_binary_alloy("micro",
                              material.liquidus_temperature,
                              material.solidus_temperature,
                              material.melting_temperature,
                              material.partition_coefficient,
                              material.eutectic_interval);
    const auto fail = [](const std::string &message) { throw macro::InputError(prefix + message); };
    if (!(parameters.cooling_rate > 0.) || !std::isfinite(parameters.cooling_rate))
      fail("Micro path/Cooling rate = " + str(parameters.cooling_rate) +
           ": it must be positive (K/s, the rate -dT/dt at which the RVE cools)");
    if (!(parameters.solid_diffusivity >= 0.) || !std::isfinite(parameters.solid_diffusivity))
      fail("Micro path/Solid diffusivity = " + str(parameters.solid_diffusivity) +
           ": it must be >= 0 (m^2/s; 0 = no back-diffusion, the Scheil limit)");
    if (!(parameters.mean_grain_diameter > 0.) || !std::isfinite(parameters.mean_grain_diameter))
      fail("Micro path/Mean grain diameter = " + str(parameters.mean_grain_diameter) +
           ": it must be positive (m)");
    if (!(parameters.temperature_step > 0.) ||
        !(parameters.temperature_step <= material.eutectic_interval))
      fail("Micro path/Temperature step = " + str(parameters.temperature_step) +
           " K: it must be positive and at most Material/Eutectic interval = " +
           str(material.eutectic_interval) +
           " K, so that the table has a row inside the eutectic interval");
  }

  micro::AlloyParameters
  micro_alloy(const macro::ThermalParameters::Material &material,
              const MicroPathParameters &parameters)
  {
    micro::AlloyParameters alloy;
    alloy.partition_coefficient = material.partition_coefficient;
    alloy.melting_temperature   = material.melting_temperature;
    alloy.eutectic_temperature  = material.solidus_temperature;
    alloy.liquidus_slope =
        (material.liquidus_temperature - material.melting_temperature) / alloy.nominal_composition;
    alloy.solid_diffusivity = parameters.solid_diffusivity;
    return alloy;
  }

  MicroPathResult
  compute_micro_path(const macro::ThermalParameters::Material &material,
                     const MicroPathParameters &parameters)
  {
    check_micro_path(material, parameters);
    const auto start = std::chrono::steady_clock::now();
    MicroPathResult result;
    try
    {
      micro::RandomNucleiParameters nuclei;
      nuclei.n_grains            = parameters.n_grains;
      nuclei.mean_grain_diameter = parameters.mean_grain_diameter;
      nuclei.seed                = parameters.seed;
      const micro::Topology topology =
          micro::tessellate(micro::generate_random_nuclei(nuclei), micro::BoundaryKind::box);

      micro::RveSolidificationParameters solidification;
      solidification.alloy        = micro_alloy(material, parameters);
      solidification.model        = micro::SolidificationModel::back_diffusion;
      solidification.grid.n_cells = parameters.grid_cells;
      micro::RveSolidification rve(topology, solidification);

      // Cool to the eutectic: a target just below 1 is never reached by
      // primary solidification unless the solid absorbs all the solute.
      micro::CoolingParameters cooling;
      cooling.cooling_rate              = -parameters.cooling_rate;
      cooling.temperature_step          = parameters.temperature_step;
      cooling.target_solid_fraction     = 1. - 1e-7;
      const micro::CoolingResult cooled = micro::cool_to_solid_fraction(rve, cooling);

      double last_fraction = 0.;
      for (const micro::SolidificationRecord &record : cooled.history)
        if (record.temperature > solidification.alloy.eutectic_temperature)
        {
          last_fraction = record.solid_fraction >= 1. - 2e-6 ? 1. : record.solid_fraction;
          result.primary.emplace_back(record.temperature, last_fraction);
        }
      result.eutectic_fraction = rve.eutectic_reached() ? 1. - last_fraction : 0.;
      result.n_grains          = topology.n_grains();
      result.n_channels        = topology.n_channels();
      result.n_boundary_faces  = topology.n_boundary_faces();
      result.n_steps           = cooled.history.size();
    }
    catch (const micro::InputError &e)
    {
      throw macro::InputError(prefix + "micro refused the RVE (" + e.what() +
                              "); its alloy comes from Material/Melting temperature, Partition "
                              "coefficient, Liquidus temperature, Solidus temperature and Micro "
                              "path/Solid diffusivity");
    }
    catch (const std::exception &e)
    {
      throw macro::InputError(prefix + "computing the path with micro failed: " + e.what() +
                              " (try another Micro path/Seed or Number of grains)");
    }
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  std::unique_ptr<macro::TabulatedPath>
  make_micro_path(const MicroPathResult &result, const macro::ThermalParameters::Material &material)
  {
    return std::make_unique<macro::TabulatedPath>(
        macro::TabulatedPath::with_eutectic_release(result.primary,
                                                    material.solidus_temperature,
                                                    material.eutectic_interval,
                                                    "the micro path"));
  }

  void
  write_path_csv(const macro::TabulatedPath &path, std::ostream &out)
  {
    out << "temperature_K,solid_fraction\n" << std::setprecision(17);
    for (const auto &[temperature, fraction] : path.points())
      out << temperature << "," << fraction << "\n";
  }
} // namespace hottear::coupling
