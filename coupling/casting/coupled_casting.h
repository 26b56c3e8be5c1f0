#pragma once

#include <macro/feeding/feeding_parameters.h>
#include <macro/mechanics/staggered_casting.h>

#include <coupling/casting/coupled_laws.h>
#include <coupling/casting/coupling_parameters.h>
#include <coupling/casting/point_fields.h>
#include <coupling/casting/rve_pool.h>

#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace hottear::coupling
{
  /** One line of events.csv: something happened to a point's RVE and what the run did about it. */
  struct CouplingEvent
  {
    double time = 0.;
    unsigned int point = 0;
    std::string reason;
    std::string action;
  };

  /** Per-point bookkeeping of the hot-tear risk (summary.json's critical_point). */
  struct RiskHistory
  {
    /** s; -1 = not yet. */
    double torn_time = -1.;
    std::string torn_reason;
    double first_pore_time = -1.;
    double lowest_margin   = std::numeric_limits<double>::infinity();
    double lowest_margin_time = -1.;
  };

  /**
   * The coupled casting (docs/coupling.md): StaggeredCasting's macro steps
   * with an RVE at each coupled point, advanced after every successful macro
   * step through StaggeredCasting's StepCheck, before the step is committed:
   *  1. the points' T, g_s, strain rate D and liquid pressure P at the
   *     step's end (PointFields) and, for Selection = automatic, the new
   *     points whose cell entered the g_s window;
   *  2. every RVE over the step (RvePool: threads, ranks, sub-step retries);
   *  3. an RVE that still fails cuts the macro step (thermal, mechanics and
   *     every RVE go back), up to Coupling/Maximum cuts; then its output is
   *     interpolated from similar points and flagged, and the run stops
   *     when more than Coupling/Maximum failed fraction of the points failed;
   *  4. two-way: the step is solved again with the RVEs' new responses
   *     (CoupledLaws) until they change by less than Coupling/Two-way
   *     tolerance.
   * References @p casting (set up; must outlive this object).
   */
  template <int dim> class CoupledCasting
  {
  public:
    CoupledCasting(macro::StaggeredCasting<dim> &casting,
                   const CouplingParameters &parameters,
                   const DummyRve::Settings &dummy,
                   const macro::FeedingParameters &feeding);

    /**
     * Places the list points (InputError naming the point outside the metal)
     * and installs the step check and, two-way, the laws. Collective.
     */
    void
    setup();

    const std::vector<CoupledPoint> &
    points() const
    {
      return pool.points();
    }
    const std::vector<CouplingEvent> &
    events() const
    {
      return event_log;
    }
    const std::vector<RiskHistory> &
    risk_histories() const
    {
      return risks;
    }
    /** The last accepted PointValues of every point (classical criteria at the points). */
    const std::vector<PointValues> &
    point_values() const
    {
      return values;
    }
    /** Hot-tear risk of point @p id: 1 if torn, else min(1, pore fraction / Risk pore fraction). */
    double
    risk(const unsigned int id) const;
    const CouplingParameters &
    get_parameters() const
    {
      return parameters;
    }
    unsigned long
    n_rve_steps() const
    {
      return pool.n_rve_steps();
    }
    double
    rve_wall_time() const
    {
      return pool.total_cost();
    }
    /** Accepted macro steps, RVE-caused cuts, two-way solves (iterations) in total and the most in one step. */
    unsigned long n_macro_steps = 0, n_cuts = 0, n_two_way_solves = 0, n_reused = 0;
    unsigned int most_two_way_iterations = 0;
    /** Two-way quadrature-point uses of the RVEs' laws and permeabilities. */
    const CoupledLaws<dim> *
    laws() const
    {
      return coupled_laws.get();
    }

    /** Every rank's part of the coupling state (points, RVEs, exchange, events), binary. */
    void
    save(std::ostream &out) const;
    void
    load(std::istream &in);

  private:
    typename macro::StaggeredCasting<dim>::StepVerdict
    check_step(const double start, const double end);
    /** Automatic selection: new points among the cells that entered the window. */
    void
    select_new_points(const double start, std::vector<PointValues> &now);
    void
    log(const double time, const unsigned int point, const std::string &reason, const std::string &action);
    void
    record_risks(const double time);

    macro::StaggeredCasting<dim> &casting;
    CouplingParameters parameters;
    macro::FeedingParameters feeding;
    RvePool pool;
    PointFields<dim> fields;
    /** Automatic selection: every metal cell centre, and its values at the last accepted step. */
    std::unique_ptr<PointFields<dim>> candidates;
    std::vector<std::array<double, 3>> candidate_centres;
    std::vector<PointValues> candidate_values;
    std::vector<char> candidate_taken;
    /** The candidates of the step being tried (committed with it). */
    std::vector<unsigned int> pending_candidates;
    std::vector<PointValues> pending_values;
    std::unique_ptr<CoupledLaws<dim>> coupled_laws;
    std::vector<PointValues> values;
    std::vector<CouplingEvent> event_log;
    std::vector<RiskHistory> risks;
    unsigned int cuts_this_step = 0, iterations_this_step = 0;
    /** s: the end of the step whose RVE failure is being cut. */
    double failing_until = 0.;
    std::size_t n_located = 0;
  };
} // namespace hottear::coupling
