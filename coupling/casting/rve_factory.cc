#include <deal.II/base/parameter_handler.h>

#include <macro/base/exceptions.h>
#include <macro/base/parameter_checks.h>

#include <coupling/casting/granular_point.h>
#include <coupling/casting/rve_factory.h>
#include <coupling/rve/macro_run.h>
#include <coupling/rve/rve_scene.h>
#include <coupling/scene/scene_io.h>

#include <limits>
#include <map>
#include <mutex>

namespace hottear::coupling
{
  namespace
  {
    /** Reads Coupling/Granular/RVE scene with `hottear rve`'s reader (errors name the entry and the file). */
    micro::GranularRveParameters
    read_granular_scene(const std::string &file)
    {
      const std::string entry = "Coupling/Granular/RVE scene = " + file;
      RveScene scene;
      try
      {
        dealii::ParameterHandler prm;
        declare_rve_parameters(prm);
        CommandLine command_line;
        command_line.command    = "cast";
        command_line.scene_file = file;
        read_scene(prm, command_line);
        scene = parse_rve_scene(prm, file);
      }
      catch (const std::exception &e)
      {
        throw macro::InputError(entry + ": " + e.what());
      }
      if (!scene.nuclei_file.empty())
        throw macro::InputError(entry + ": Microstructure/Nuclei file = " + scene.nuclei_file +
                                ": the coupled RVEs take random nuclei (one seed per point)");
      return granular_rve_parameters(scene);
    }

    /** The scene's RVE, read once per file for the whole run. */
    const micro::GranularRveParameters &
    granular_scene(const std::string &file)
    {
      static std::mutex mutex;
      static std::map<std::string, micro::GranularRveParameters> scenes;
      const std::lock_guard<std::mutex> lock(mutex);
      auto it = scenes.find(file);
      if (it == scenes.end())
        it = scenes.emplace(file, read_granular_scene(file)).first;
      return it->second;
    }
  } // namespace

  void
  check_rve_available(const CouplingParameters &parameters)
  {
    if (parameters.rve != "granular")
      return;
    if (parameters.rve_scene.empty())
      throw macro::InputError("Coupling/RVE = granular needs Coupling/Granular/RVE scene (an RVE "
                              "scene file in the format of hottear rve)");
    if (parameters.reuse_threshold > 0.)
      throw macro::InputError("Coupling/Reuse threshold = " + macro::parameter_checks::str(parameters.reuse_threshold) +
                              " with Coupling/RVE = granular: a point cannot take another point's "
                              "granular state (another seed, another tessellation); use 0");
    granular_scene(parameters.rve_scene);
  }

  std::unique_ptr<micro::MicroModel>
  make_rve(const CouplingParameters &parameters,
           const DummyRve::Settings &dummy,
           const unsigned int point,
           const double start_time,
           const double temperature)
  {
    check_rve_available(parameters);
    if (parameters.rve == "granular")
    {
      micro::GranularRveParameters rve = granular_scene(parameters.rve_scene);
      rve.nuclei.seed                  = parameters.seed + point;
      return std::make_unique<GranularPoint>(rve, dummy, parameters.window_lower, start_time, temperature);
    }
    DummyRve::Settings settings = dummy;
    for (const InjectedFailure &f : parameters.dummy.failures)
      if (f.point == point)
      {
        settings.failure_time = f.time;
        // retry: the first advance fails, its sub-steps pass; cut: the first
        // attempt and its sub-step retry fail, the cut step passes.
        settings.failure_count = f.kind == "retry" ? 1 :
                                 f.kind == "cut" ? 1 + (parameters.retry_substeps > 0 ? 1 : 0) :
                                                   std::numeric_limits<unsigned int>::max();
      }
    return std::make_unique<DummyRve>(settings, parameters.seed + point, start_time, temperature);
  }
} // namespace hottear::coupling
