#include <deal.II/base/mpi.h>

#include <macro/base/exceptions.h>

#include <coupling/casting/coupled_casting.h>

#include <algorithm>
#include <cstdint>
#include <istream>
#include <numeric>
#include <ostream>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    std::string
    seconds(const double t)
    {
      std::ostringstream s;
      s.precision(6);
      s << t;
      return s.str();
    }

    micro::MacroInput
    to_input(const PointValues &v)
    {
      micro::MacroInput input;
      input.strain_rate     = v.strain_rate;
      input.liquid_pressure = v.liquid_pressure;
      input.temperature_end = v.temperature;
      return input;
    }
  } // namespace

  template <int dim>
  CoupledCasting<dim>::CoupledCasting(macro::StaggeredCasting<dim> &casting,
                                      const CouplingParameters &parameters,
                                      const DummyRve::Settings &dummy,
                                      const macro::FeedingParameters &feeding)
      : casting(casting),
        parameters(parameters),
        feeding(feeding),
        pool(parameters, dummy, casting.thermal().get_triangulation().get_communicator()),
        fields(casting, feeding.ambient_pressure)
  {
  }

  template <int dim>
  void
  CoupledCasting<dim>::setup()
  {
    const double t = casting.thermal().time();
    if (parameters.selection == "list")
    {
      for (unsigned int i = 0; i < parameters.points.size(); ++i)
        if (!fields.add(parameters.points[i]))
        {
          const auto &p = parameters.points[i];
          throw macro::InputError("Coupling/Points: point " + std::to_string(i) + " at (" +
                                  seconds(p[0]) + ", " + seconds(p[1]) +
                                  ") m is not in the metal of the casting (outside the domain "
                                  "or in the mould)");
        }
      values = fields.evaluate();
      for (unsigned int i = 0; i < parameters.points.size(); ++i)
        pool.add_point(parameters.points[i], t, values[i].temperature);
      pool.accept_points();
    }
    else
    {
      candidates        = std::make_unique<PointFields<dim>>(casting, feeding.ambient_pressure);
      candidate_centres = fields.metal_cell_centres();
      for (const auto &c : candidate_centres)
        candidates->add(c);
      candidate_values = candidates->evaluate();
      candidate_taken.assign(candidate_centres.size(), 0);
    }
    n_located = fields.size();
    risks.assign(pool.points().size(), RiskHistory());
    if (parameters.mode == "two-way")
    {
      coupled_laws = std::make_unique<CoupledLaws<dim>>(parameters,
                                                        feeding.permeability_length,
                                                        feeding.kozeny_carman_constant);
      const CoupledLaws<dim> *laws = coupled_laws.get();
      casting.mutable_mechanics().set_law_selector(
          [laws](const dealii::Point<dim> &x, const double, const double gs, const bool)
          { return laws->law(x, gs); });
      if (auto *darcy = casting.mutable_feeding())
        darcy->set_permeability(std::shared_ptr<const macro::Permeability<dim>>(
            coupled_laws.get(), [](const macro::Permeability<dim> *) {}));
    }
    casting.set_step_check([this](const double start, const double end)
                           { return check_step(start, end); });
  }

  template <int dim>
  double
  CoupledCasting<dim>::risk(const unsigned int id) const
  {
    const CoupledPoint &p = pool.points()[id];
    // A point that tore stays torn (its risk never goes down).
    if (p.output.status == micro::MicroStatus::torn ||
        (id < risks.size() && risks[id].torn_time >= 0.))
      return 1.;
    return std::min(1., p.output.pore_fraction / parameters.risk_pore_fraction);
  }

  template <int dim>
  void
  CoupledCasting<dim>::log(const double time,
                           const unsigned int point,
                           const std::string &reason,
                           const std::string &action)
  {
    event_log.push_back({ time, point, reason, action });
  }

  template <int dim>
  void
  CoupledCasting<dim>::select_new_points(const double start, std::vector<PointValues> &now)
  {
    const std::vector<PointValues> cand = candidates->evaluate();
    std::vector<unsigned int> entered;
    for (unsigned int c = 0; c < cand.size(); ++c)
      if (!candidate_taken[c] && cand[c].solid_fraction >= parameters.window_lower &&
          cand[c].solid_fraction <= parameters.window_upper)
        entered.push_back(c);
    // The highest classical criterion first (brittle-range strain), then by place.
    std::stable_sort(entered.begin(),
                     entered.end(),
                     [&](const unsigned int a, const unsigned int b)
                     { return cand[a].brittle_strain > cand[b].brittle_strain; });
    for (const unsigned int c : entered)
    {
      if (parameters.maximum_points > 0 && pool.points().size() >= parameters.maximum_points)
        break;
      fields.add(candidate_centres[c]);
      pool.add_point(candidate_centres[c], start, candidate_values[c].temperature);
      now.push_back(cand[c]);
    }
    pending_candidates = entered;
    pending_values     = cand;
  }

  template <int dim>
  typename macro::StaggeredCasting<dim>::StepVerdict
  CoupledCasting<dim>::check_step(const double start, const double end)
  {
    using Verdict = typename macro::StaggeredCasting<dim>::StepVerdict;
    const double dt = end - start;
    std::vector<PointValues> now = fields.evaluate();
    if (candidates)
      select_new_points(start, now);
    std::vector<micro::MacroInput> inputs;
    for (const auto &v : now)
      inputs.push_back(to_input(v));
    const std::vector<unsigned int> failed = pool.advance(inputs, dt);
    ++iterations_this_step;

    const auto reject = [&]()
    {
      pool.reject_step();
      fields.resize(n_located);
    };
    if (!failed.empty())
    {
      if (cuts_this_step < parameters.maximum_cuts)
      {
        // The cuts of one failure count until a step gets past where it failed.
        if (cuts_this_step == 0)
          failing_until = end;
        ++cuts_this_step;
        ++n_cuts;
        std::string reason;
        for (const unsigned int id : failed)
        {
          log(end, id, pool.trial_output(id).reason,
              "macro step from t = " + seconds(start) + " s cut to " + seconds(0.5 * dt) + " s");
          reason += (reason.empty() ? "" : "; ") + std::string("point ") + std::to_string(id) +
                    ": " + pool.trial_output(id).reason;
        }
        reject();
        iterations_this_step = 0;
        Verdict v;
        v.action = Verdict::cut;
        v.reason = "Coupling: RVE failure at t = " + seconds(end) + " s (" + reason + ")";
        return v;
      }
      for (const unsigned int id : failed)
      {
        pool.mark_failed(id);
        log(end, id, pool.trial_output(id).reason,
            "still failing after " + std::to_string(cuts_this_step) +
                " cuts: output interpolated from similar points from now on (status "
                "interpolated)");
      }
      unsigned int n_failed = 0;
      for (const auto &p : pool.points())
        n_failed += p.failed;
      const std::size_t n_points = pool.points().size();
      if (n_failed > parameters.maximum_failed_fraction * n_points)
      {
        std::string which;
        for (const unsigned int id : failed)
          which += "; point " + std::to_string(id) + ": " + pool.trial_output(id).reason;
        throw macro::SolverError(
            "Coupling: " + std::to_string(n_failed) + " of " + std::to_string(n_points) +
            " points failed, more than Coupling/Maximum failed fraction = " +
            seconds(parameters.maximum_failed_fraction) + "; the run stops at t = " +
            seconds(start) + " s (failing in the step to " + seconds(end) + " s after " +
            std::to_string(cuts_this_step) + " cuts" + which + ")");
      }
    }

    if (coupled_laws)
    {
      std::vector<Exchange> next;
      for (unsigned int i = 0; i < pool.points().size(); ++i)
        next.push_back(pool.points()[i].failed ?
                           Exchange() :
                           make_exchange(pool.points()[i].location,
                                         pool.trial_output(i),
                                         feeding.permeability_length,
                                         feeding.kozeny_carman_constant));
      const double change = coupled_laws->change(next);
      if (change > parameters.two_way_tolerance &&
          iterations_this_step < parameters.two_way_iterations)
      {
        coupled_laws->set(next);
        reject();
        Verdict v;
        v.action = Verdict::redo;
        return v;
      }
      if (change > parameters.two_way_tolerance)
        log(end, 0, "two-way exchange changed by " + seconds(change) + " > Coupling/Two-way tolerance",
            "step accepted after Coupling/Two-way iterations = " +
                std::to_string(parameters.two_way_iterations) + " solves");
      coupled_laws->set(next);
    }

    for (const unsigned int id : pool.retried())
      log(end, id, "RVE failed over the whole step", pool.trial_output(id).reason);
    n_reused += pool.reused().size();
    pool.accept_step();
    n_located = fields.size();
    if (candidates)
    {
      for (const unsigned int c : pending_candidates)
        if (std::find_if(pool.points().begin(),
                         pool.points().end(),
                         [&](const CoupledPoint &p) { return p.location == candidate_centres[c]; }) !=
            pool.points().end())
          candidate_taken[c] = 1;
      candidate_values = pending_values;
    }
    values = now;
    risks.resize(pool.points().size());
    record_risks(end);
    n_two_way_solves += iterations_this_step;
    most_two_way_iterations = std::max(most_two_way_iterations, iterations_this_step);
    iterations_this_step = 0;
    if (end >= failing_until * (1. - 1e-12))
      cuts_this_step = 0;
    ++n_macro_steps;
    return Verdict();
  }

  template <int dim>
  void
  CoupledCasting<dim>::record_risks(const double time)
  {
    for (unsigned int i = 0; i < pool.points().size(); ++i)
    {
      const CoupledPoint &p = pool.points()[i];
      RiskHistory &r        = risks[i];
      if (p.output.status == micro::MicroStatus::torn && r.torn_time < 0.)
      {
        r.torn_time   = time;
        r.torn_reason = p.output.reason;
        log(time, i, "torn: " + p.output.reason, "reported as a hot tear at this point");
      }
      if (p.output.pore_fraction > 0. && r.first_pore_time < 0.)
        r.first_pore_time = time;
      if (!p.failed && p.output.cavitation_margin < r.lowest_margin)
      {
        r.lowest_margin      = p.output.cavitation_margin;
        r.lowest_margin_time = time;
      }
    }
  }

  template <int dim>
  void
  CoupledCasting<dim>::save(std::ostream &out) const
  {
    const auto put = [&](const auto &value)
    { out.write(reinterpret_cast<const char *>(&value), sizeof(value)); };
    const auto put_string = [&](const std::string &s)
    {
      put(static_cast<std::uint64_t>(s.size()));
      out.write(s.data(), s.size());
    };
    pool.save(out);
    put(static_cast<std::uint64_t>(event_log.size()));
    for (const auto &e : event_log)
    {
      put(e.time);
      put(e.point);
      put_string(e.reason);
      put_string(e.action);
    }
    put(static_cast<std::uint64_t>(risks.size()));
    for (const auto &r : risks)
    {
      put(r.torn_time);
      put_string(r.torn_reason);
      put(r.first_pore_time);
      put(r.lowest_margin);
      put(r.lowest_margin_time);
    }
    put(static_cast<std::uint64_t>(values.size()));
    out.write(reinterpret_cast<const char *>(values.data()), values.size() * sizeof(PointValues));
    put(static_cast<std::uint64_t>(candidate_taken.size()));
    out.write(candidate_taken.data(), candidate_taken.size());
    put(static_cast<std::uint64_t>(candidate_values.size()));
    out.write(reinterpret_cast<const char *>(candidate_values.data()),
              candidate_values.size() * sizeof(PointValues));
    for (const unsigned long n : { n_macro_steps, n_cuts, n_two_way_solves, n_reused })
      put(n);
    put(most_two_way_iterations);
    const std::uint8_t two_way = coupled_laws != nullptr;
    put(two_way);
    if (coupled_laws)
      coupled_laws->save(out);
  }

  template <int dim>
  void
  CoupledCasting<dim>::load(std::istream &in)
  {
    const auto get = [&](auto &value) { in.read(reinterpret_cast<char *>(&value), sizeof(value)); };
    const auto get_size = [&]()
    {
      std::uint64_t n = 0;
      get(n);
      if (!in || n > (1ull << 28))
        throw macro::SolverError("coupling state: a corrupt count");
      return n;
    };
    const auto get_string = [&]()
    {
      std::string s(get_size(), '\0');
      in.read(s.data(), s.size());
      return s;
    };
    pool.load(in);
    event_log.resize(get_size());
    for (auto &e : event_log)
    {
      get(e.time);
      get(e.point);
      e.reason = get_string();
      e.action = get_string();
    }
    risks.resize(get_size());
    for (auto &r : risks)
    {
      get(r.torn_time);
      r.torn_reason = get_string();
      get(r.first_pore_time);
      get(r.lowest_margin);
      get(r.lowest_margin_time);
    }
    values.resize(get_size());
    in.read(reinterpret_cast<char *>(values.data()), values.size() * sizeof(PointValues));
    const auto n_taken = get_size();
    if (n_taken != candidate_taken.size())
      throw macro::SolverError("coupling state: " + std::to_string(n_taken) +
                               " candidate cells, this run has " +
                               std::to_string(candidate_taken.size()) +
                               " (Coupling/Selection differs)");
    in.read(candidate_taken.data(), n_taken);
    candidate_values.resize(get_size());
    in.read(reinterpret_cast<char *>(candidate_values.data()),
            candidate_values.size() * sizeof(PointValues));
    for (unsigned long *n : { &n_macro_steps, &n_cuts, &n_two_way_solves, &n_reused })
      get(*n);
    get(most_two_way_iterations);
    std::uint8_t two_way = 0;
    get(two_way);
    if ((two_way != 0) != (coupled_laws != nullptr))
      throw macro::SolverError("coupling state: written with Coupling/Mode " +
                               std::string(two_way ? "two-way" : "one-way") +
                               ", this run has " + parameters.mode);
    if (coupled_laws)
      coupled_laws->load(in);
    if (!in)
      throw macro::SolverError("coupling state: the file is truncated");
    // The points' fields again, in the checkpoint's order.
    fields.resize(0);
    for (const auto &p : pool.points())
      if (!fields.add(p.location))
        throw macro::SolverError("coupling state: point " + std::to_string(p.id) +
                                 " is not in this mesh's metal");
    n_located = fields.size();
  }

  template class CoupledCasting<2>;
  template class CoupledCasting<3>;
} // namespace hottear::coupling
