#include <deal.II/base/utilities.h>

#include <macro/base/exceptions.h>
#include <macro/base/parameter_checks.h>

#include <coupling/casting/coupling_parameters.h>

#include <cmath>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    using macro::InputError;
    using macro::parameter_checks::str;

    /** "x,y; x,y" -> points (m); InputError naming the entry for a malformed item. */
    std::vector<std::array<double, 3>>
    parse_points(const std::string &text)
    {
      std::vector<std::array<double, 3>> points;
      for (const std::string &item : dealii::Utilities::split_string_list(text, ';'))
      {
        if (item.empty())
          continue;
        const auto parts = dealii::Utilities::split_string_list(item, ',');
        std::array<double, 3> p{ { 0., 0., 0. } };
        bool ok = parts.size() >= 2 && parts.size() <= 3;
        for (unsigned int d = 0; ok && d < parts.size(); ++d)
        {
          char *end  = nullptr;
          p[d]       = std::strtod(parts[d].c_str(), &end);
          ok         = end != parts[d].c_str() && *end == '\0' && std::isfinite(p[d]);
        }
        if (!ok)
          throw InputError("Coupling/Points: '" + item +
                           "' is not a point (x,y or x,y,z in metres, points separated by ';')");
        points.push_back(p);
      }
      return points;
    }

    std::vector<InjectedFailure>
    parse_failures(const std::string &text)
    {
      std::vector<InjectedFailure> failures;
      for (const std::string &item : dealii::Utilities::split_string_list(text, ';'))
      {
        if (item.empty())
          continue;
        const auto parts = dealii::Utilities::split_string_list(item, ':');
        InjectedFailure f;
        bool ok = parts.size() == 3;
        if (ok)
        {
          char *end = nullptr;
          const long point = std::strtol(parts[0].c_str(), &end, 10);
          ok = end != parts[0].c_str() && *end == '\0' && point >= 0;
          f.point = static_cast<unsigned int>(point);
          f.time  = std::strtod(parts[1].c_str(), &end);
          ok      = ok && end != parts[1].c_str() && *end == '\0' && f.time > 0.;
          f.kind  = parts[2];
          ok = ok && (f.kind == "retry" || f.kind == "cut" || f.kind == "persistent");
        }
        if (!ok)
          throw InputError("Coupling/Dummy/Failure: '" + item +
                           "' is not POINT:TIME:KIND (point index, time > 0 in s, kind retry | "
                           "cut | persistent)");
        failures.push_back(f);
      }
      return failures;
    }
  } // namespace

  void
  CouplingParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    const CouplingParameters d;
    prm.enter_subsection("Coupling");
    prm.declare_entry("Mode",
                      d.mode,
                      Anything(),
                      "none | one-way (the RVEs follow the casting: per-point histories and a "
                      "risk field) | two-way (FE2: the RVEs' tangents and permeabilities replace "
                      "the macro mushy-zone law and Kozeny-Carman around their points)");
    prm.declare_entry("Selection",
                      d.selection,
                      Selection("list|automatic"),
                      "list: the Points entry; automatic: the metal cells whose centre's g_s "
                      "enters the window, ranked by the brittle-range strain when capped");
    prm.declare_entry("Points", "", Anything(), "x,y; x,y; ... (m): the points of a list selection");
    prm.declare_entry("Window lower solid fraction",
                      str(d.window_lower),
                      Double(),
                      "Automatic selection: a cell becomes a point when its g_s enters "
                      "[lower, upper]; two-way: where the RVE replaces the macro laws");
    prm.declare_entry("Window upper solid fraction", str(d.window_upper), Double(), "See lower");
    prm.declare_entry("Maximum points",
                      std::to_string(d.maximum_points),
                      Integer(0),
                      "Automatic selection: at most this many points, those with the highest "
                      "brittle-range strain when they enter the window; 0 = no cap");
    prm.declare_entry("Seed", std::to_string(d.seed), Integer(0), "Point i's RVE gets Seed + i");
    prm.declare_entry("RVE", d.rve, Selection("dummy|granular"),
                      "dummy (analytic response, docs/coupling.md) | granular (micro/)");
    prm.declare_entry("Retry sub-steps",
                      std::to_string(d.retry_substeps),
                      Integer(0),
                      "A failed RVE advance is retried in this many sub-steps (0 = no retry)");
    prm.declare_entry("Maximum cuts",
                      std::to_string(d.maximum_cuts),
                      Integer(0),
                      "Cuts of the macro step for an RVE that still fails; then its output is "
                      "interpolated from similar points and flagged");
    prm.declare_entry("Maximum failed fraction",
                      str(d.maximum_failed_fraction),
                      Double(0., 1.),
                      "The run stops when more than this fraction of the points failed");
    prm.declare_entry("Reuse threshold",
                      str(d.reuse_threshold),
                      Double(0.),
                      "Points whose inputs differ by less than this share one RVE solve (g_s "
                      "at both ends of the step, D relative to the larger rate, P relative to "
                      "the larger distance from the cavitation pressure); 0 = every point solves");
    prm.declare_entry("Influence radius",
                      str(d.influence_radius),
                      Double(0.),
                      "Two-way: quadrature points whose nearest RVE point is closer than this "
                      "(m) take that RVE's response");
    prm.declare_entry("Two-way tolerance",
                      str(d.two_way_tolerance),
                      Double(0.),
                      "Two-way: the step is repeated until the exchanged tangents and "
                      "permeability ratios change by less than this (relative)");
    prm.declare_entry("Two-way iterations",
                      std::to_string(d.two_way_iterations),
                      Integer(1),
                      "Two-way: at most this many solves of one macro step");
    prm.declare_entry("Threads", std::to_string(d.threads), Integer(1),
                      "Threads advancing this rank's RVEs");
    prm.declare_entry("Risk pore fraction",
                      str(d.risk_pore_fraction),
                      Double(0.),
                      "Pore fraction at which the hot-tear risk indicator reaches 1 (a torn "
                      "RVE has risk 1)");
    prm.enter_subsection("Dummy");
    prm.declare_entry("Viscosity factor",
                      str(d.dummy.viscosity_factor),
                      Double(0.),
                      "The dummy's viscosity over the macro mushy-zone law's (Mechanics/Mush "
                      "liquid viscosities); 1 reproduces the macro law");
    prm.declare_entry("Rate exponent",
                      str(d.dummy.rate_exponent),
                      Double(0.),
                      "m in eta = factor eta_l (|D| / D_0)^(m - 1): 1 is Newtonian");
    prm.declare_entry("Reference rate", str(d.dummy.reference_rate), Double(0.), "D_0 (1/s)");
    prm.declare_entry("Tear pore fraction",
                      str(d.dummy.tear_pore_fraction),
                      Double(0.),
                      "The dummy RVE is torn when its pore fraction reaches this");
    prm.declare_entry("Size", str(d.dummy.size), Double(0.),
                      "Edge of the dummy RVE (m): liquid supply = tr(D) Size^2");
    prm.declare_entry("Failure",
                      "",
                      Anything(),
                      "For tests: POINT:TIME:KIND; ... makes point POINT fail the advances "
                      "covering TIME (s); KIND retry (fixed by sub-steps), cut (fixed by cutting "
                      "the macro step), persistent (interpolated)");
    prm.leave_subsection();
    prm.enter_subsection("Granular");
    prm.declare_entry("RVE scene", "", Anything(), "The granular RVE's scene (hottear rve format)");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void
  CouplingParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    mode                    = prm.get("Mode");
    selection               = prm.get("Selection");
    points                  = parse_points(prm.get("Points"));
    window_lower            = prm.get_double("Window lower solid fraction");
    window_upper            = prm.get_double("Window upper solid fraction");
    maximum_points          = prm.get_integer("Maximum points");
    seed                    = prm.get_integer("Seed");
    rve                     = prm.get("RVE");
    retry_substeps          = prm.get_integer("Retry sub-steps");
    maximum_cuts            = prm.get_integer("Maximum cuts");
    maximum_failed_fraction = prm.get_double("Maximum failed fraction");
    reuse_threshold         = prm.get_double("Reuse threshold");
    influence_radius        = prm.get_double("Influence radius");
    two_way_tolerance       = prm.get_double("Two-way tolerance");
    two_way_iterations      = prm.get_integer("Two-way iterations");
    threads                 = prm.get_integer("Threads");
    risk_pore_fraction      = prm.get_double("Risk pore fraction");
    prm.enter_subsection("Dummy");
    dummy.viscosity_factor   = prm.get_double("Viscosity factor");
    dummy.rate_exponent      = prm.get_double("Rate exponent");
    dummy.reference_rate     = prm.get_double("Reference rate");
    dummy.tear_pore_fraction = prm.get_double("Tear pore fraction");
    dummy.size               = prm.get_double("Size");
    dummy.failures           = parse_failures(prm.get("Failure"));
    prm.leave_subsection();
    prm.enter_subsection("Granular");
    rve_scene = prm.get("RVE scene");
    prm.leave_subsection();
    prm.leave_subsection();

    if (mode != "none" && mode != "one-way" && mode != "two-way")
      throw InputError("Coupling/Mode = " + mode +
                       ": unknown mode (none, one-way or two-way)" +
                       (mode == "oneway" || mode == "one way" ? "; did you mean one-way?" : ""));
    if (!(window_lower >= 0. && window_lower < window_upper && window_upper <= 1.))
      throw InputError("Coupling/Window lower solid fraction = " + str(window_lower) +
                       " and Coupling/Window upper solid fraction = " + str(window_upper) +
                       ": the window must satisfy 0 <= lower < upper <= 1");
    if (mode != "none" && selection == "list" && points.empty())
      throw InputError("Coupling/Mode = " + mode +
                       " with Coupling/Selection = list needs Coupling/Points (x,y; x,y; ... in m)");
    // sigma' scales with (max(|D|, D_0) / D_0)^(n - 1): D_0 = 0 would divide by zero.
    if (dummy.rate_exponent != 1. && !(dummy.reference_rate > 0.))
      throw InputError("Coupling/Dummy/Reference rate = " + str(dummy.reference_rate) +
                       " with Coupling/Dummy/Rate exponent = " + str(dummy.rate_exponent) +
                       ": the reference rate must be positive when the exponent is not 1");
    if (mode != "none" && rve == "dummy" && !(dummy.tear_pore_fraction > 0.))
      throw InputError("Coupling/Dummy/Tear pore fraction = " + str(dummy.tear_pore_fraction) +
                       ": it must be positive");
    if (mode != "none" && !(risk_pore_fraction > 0.))
      throw InputError("Coupling/Risk pore fraction = " + str(risk_pore_fraction) +
                       ": it must be positive");
  }
} // namespace hottear::coupling
