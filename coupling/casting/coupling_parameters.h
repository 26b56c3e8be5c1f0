#pragma once

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>
#include <vector>

namespace hottear::coupling
{
  /**
   * One injected RVE failure of the dummy RVE (Coupling/Dummy/Failure, for
   * tests of the failure policy): point @p point fails every advance that
   * covers time @p time (start < time <= end), @p count times.
   */
  struct InjectedFailure
  {
    unsigned int point = 0;
    /** s */
    double time = 0.;
    /** retry (fails once: sub-steps fix it), cut (fails the whole first macro step attempt: a cut fixes it), persistent. */
    std::string kind;
  };

  /**
   * Scene entries of the coupled run (section Coupling) with their checks:
   * which points get an RVE, which RVE, the exchange, the failure policy,
   * reuse and distribution. SI units. Reference: docs/coupling.md.
   */
  struct CouplingParameters
  {
    /** none | one-way | two-way. */
    std::string mode = "none";
    /** list | automatic. */
    std::string selection = "list";
    /** Coupling/Points (list selection), m. */
    std::vector<std::array<double, 3>> points;
    /** Coupling/Window lower and upper solid fraction: where an RVE represents the mush. */
    double window_lower = 0.85;
    double window_upper = 0.98;
    /** Automatic selection: at most this many points (0 = every cell that enters the window). */
    unsigned int maximum_points = 0;
    /** Point i's RVE gets seed + i. */
    unsigned int seed = 1;
    /** dummy | granular. */
    std::string rve = "dummy";
    /** Coupling/Granular/RVE scene (the granular RVE's scene file). */
    std::string rve_scene;

    /** Failure policy. */
    unsigned int retry_substeps  = 4;
    unsigned int maximum_cuts    = 3;
    double maximum_failed_fraction = 0.25;

    /** Points whose inputs differ by less than this (relative) share one RVE solve; 0 = off. */
    double reuse_threshold = 0.;
    /** Two-way: radius (m) around a point where its RVE replaces the macro laws. */
    double influence_radius = 0.005;
    double two_way_tolerance = 1e-6;
    unsigned int two_way_iterations = 10;
    /** Threads that advance this rank's RVEs. */
    unsigned int threads = 1;
    /** Pore fraction at which the risk indicator reaches 1. */
    double risk_pore_fraction = 0.01;

    /** Coupling/Dummy. */
    struct Dummy
    {
      double viscosity_factor = 1.;
      double rate_exponent    = 1.;
      double reference_rate   = 1e-3;
      double tear_pore_fraction = 0.01;
      double size               = 1e-3;
      std::vector<InjectedFailure> failures;
    } dummy;

    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads the entries and checks them (InputError naming the entries). */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    bool
    enabled() const
    {
      return mode != "none";
    }
  };
} // namespace hottear::coupling
