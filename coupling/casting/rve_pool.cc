#include <macro/base/exceptions.h>

#include <coupling/casting/rve_factory.h>
#include <coupling/casting/rve_pool.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <istream>
#include <ostream>
#include <sstream>
#include <thread>

namespace hottear::coupling
{
  namespace
  {
    constexpr unsigned int n_packed = 27;

    void
    pack(const micro::MacroOutput &o, const double cost, const double leader, double *v)
    {
      v[0] = static_cast<double>(o.status);
      for (unsigned int i = 0; i < 3; ++i)
      {
        v[1 + i]  = o.stress[i];
        v[4 + i]  = o.effective_stress[i];
        v[16 + i] = o.permeability[i];
        for (unsigned int j = 0; j < 3; ++j)
          v[7 + 3 * i + j] = o.tangent[i][j];
      }
      v[19] = o.liquid_supply;
      v[20] = o.cavitation_margin;
      v[21] = o.pore_fraction;
      v[22] = o.solid_fraction;
      v[23] = o.dissipation;
      v[24] = o.n_steps;
      v[25] = cost;
      v[26] = leader;
    }

    void
    unpack(const double *v, micro::MacroOutput &o)
    {
      o.status = static_cast<micro::MicroStatus>(static_cast<int>(v[0]));
      for (unsigned int i = 0; i < 3; ++i)
      {
        o.stress[i]           = v[1 + i];
        o.effective_stress[i] = v[4 + i];
        o.permeability[i]     = v[16 + i];
        for (unsigned int j = 0; j < 3; ++j)
          o.tangent[i][j] = v[7 + 3 * i + j];
      }
      o.liquid_supply     = v[19];
      o.cavitation_margin = v[20];
      o.pore_fraction     = v[21];
      o.solid_fraction    = v[22];
      o.dissipation       = v[23];
      o.n_steps           = static_cast<unsigned int>(v[24]);
    }

    /**
     * The reuse distance of two inputs: the largest of the g_s differences
     * at both ends of the step, the strain-rate difference relative to the
     * larger rate, and the pressure difference relative to the larger
     * distance from the cavitation pressure (what the response depends on).
     */
    double
    input_distance(const micro::MacroInput &a,
                   const micro::MacroInput &b,
                   const DummyRve::Settings &rve)
    {
      double rate_scale = 1e-30;
      for (unsigned int i = 0; i < 3; ++i)
        rate_scale = std::max({ rate_scale, std::abs(a.strain_rate[i]), std::abs(b.strain_rate[i]) });
      const double pressure_scale = std::max({ std::abs(a.liquid_pressure - rve.cavitation_pressure),
                                               std::abs(b.liquid_pressure - rve.cavitation_pressure),
                                               1. });
      double d = std::max({ std::abs(rve.solid_fraction(a.temperature_start) -
                                     rve.solid_fraction(b.temperature_start)),
                            std::abs(rve.solid_fraction(a.temperature_end) -
                                     rve.solid_fraction(b.temperature_end)),
                            std::abs(a.liquid_pressure - b.liquid_pressure) / pressure_scale });
      for (unsigned int i = 0; i < 3; ++i)
        d = std::max(d, std::abs(a.strain_rate[i] - b.strain_rate[i]) / rate_scale);
      return d;
    }

    /**
     * Whether two points' histories (their last accepted outputs) are alike
     * enough to share one RVE state: both torn or both not, pore fractions
     * within @p threshold of the tear pore fraction. A solve shared between
     * unlike histories would tear or un-tear the follower.
     */
    bool
    states_alike(const micro::MacroOutput &a,
                 const micro::MacroOutput &b,
                 const double threshold,
                 const DummyRve::Settings &rve)
    {
      const bool torn_a = a.status == micro::MicroStatus::torn;
      const bool torn_b = b.status == micro::MicroStatus::torn;
      return torn_a == torn_b &&
             std::abs(a.pore_fraction - b.pore_fraction) <= threshold * rve.tear_pore_fraction;
    }

    template <typename T>
    void
    put(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }
    template <typename T>
    void
    get(std::istream &in, T &value)
    {
      in.read(reinterpret_cast<char *>(&value), sizeof(T));
    }
    void
    put_string(std::ostream &out, const std::string &s)
    {
      put(out, static_cast<std::uint64_t>(s.size()));
      out.write(s.data(), s.size());
    }
    std::string
    get_string(std::istream &in)
    {
      std::uint64_t n = 0;
      get(in, n);
      if (!in || n > (1ull << 32))
        throw macro::SolverError("coupling state: a corrupt string length");
      std::string s(n, '\0');
      in.read(s.data(), n);
      return s;
    }

    /** Sends @p text from @p root to every rank. */
    std::string
    broadcast(std::string text, const unsigned int root, const MPI_Comm communicator)
    {
      unsigned long size = text.size();
      MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, root, communicator);
      text.resize(size);
      MPI_Bcast(text.data(), size, MPI_CHAR, root, communicator);
      return text;
    }
  } // namespace

  RvePool::RvePool(const CouplingParameters &parameters,
                   const DummyRve::Settings &dummy,
                   const MPI_Comm communicator)
      : parameters(parameters), dummy(dummy), communicator(communicator)
  {
    int r = 0, n = 1;
    MPI_Comm_rank(communicator, &r);
    MPI_Comm_size(communicator, &n);
    rank    = r;
    n_ranks = n;
  }

  std::unique_ptr<micro::MicroModel>
  RvePool::make(const CoupledPoint &point) const
  {
    return make_rve(parameters, dummy, point.id, point.start_time, point.temperature);
  }

  void
  RvePool::add_point(const std::array<double, 3> &location,
                     const double time,
                     const double temperature)
  {
    CoupledPoint point;
    point.id          = records.size();
    point.location    = location;
    point.start_time  = time;
    point.temperature = temperature;
    point.input.temperature_start = point.input.temperature_end = temperature;
    // Balance by measured cost: the rank whose RVEs have cost least so far
    // (a point that has not run yet counts as the mean cost of one).
    std::vector<double> load(n_ranks, 0.);
    for (const auto &p : records)
      load[p.owner] += p.cost + 1e-6;
    point.owner = std::min_element(load.begin(), load.end()) - load.begin();
    records.push_back(point);
    rves.emplace_back(point.owner == rank ? make(point) : nullptr);
    step_start.emplace_back();
    advanced_this_step.push_back(0);
  }

  void
  RvePool::drop_pending_points()
  {
    records.resize(n_accepted_points);
    rves.resize(n_accepted_points);
    step_start.resize(n_accepted_points);
    advanced_this_step.resize(n_accepted_points);
  }

  bool
  RvePool::advance_point(const unsigned int id, const micro::MacroInput &input, const double dt)
  {
    micro::MicroModel &rve = *rves[id];
    micro::MacroOutput out;
    try
    {
      out = rve.advance(input, dt);
      advanced_this_step[id] = 1;
      const unsigned int n = parameters.retry_substeps;
      if (out.status == micro::MicroStatus::failed && n > 0)
      {
        rve.restore();
        std::ostringstream snapshot;
        rve.save(snapshot);
        step_start[id]   = snapshot.str();
        unsigned int steps = out.n_steps;
        for (unsigned int k = 0; k < n; ++k)
        {
          micro::MacroInput sub = input;
          const double dT       = input.temperature_end - input.temperature_start;
          sub.temperature_start = input.temperature_start + dT * k / n;
          sub.temperature_end   = k + 1 == n ? input.temperature_end :
                                               input.temperature_start + dT * (k + 1) / n;
          out = rve.advance(sub, dt / n);
          steps += out.n_steps;
          if (out.status == micro::MicroStatus::failed)
            break;
        }
        out.n_steps = steps;
        if (out.status != micro::MicroStatus::failed)
          out.reason = "recovered in " + std::to_string(n) + " sub-steps";
      }
    }
    catch (const std::exception &e)
    {
      out        = micro::MacroOutput();
      out.status = micro::MicroStatus::failed;
      out.reason = std::string("the RVE threw: ") + e.what();
    }
    trial[id] = out;
    return out.status != micro::MicroStatus::failed;
  }

  std::vector<unsigned int>
  RvePool::advance(std::vector<micro::MacroInput> inputs, const double dt)
  {
    const std::size_t n = records.size();
    trial.assign(n, micro::MacroOutput());
    trial_cost.assign(n, 0.);
    for (std::size_t i = 0; i < n; ++i)
      inputs[i].temperature_start = records[i].temperature;
    trial_input = inputs;
    retried_points.clear();
    reused_points.clear();

    // This rank's points to solve, and those that take a similar point's solve.
    std::vector<unsigned int> leaders;
    std::vector<std::pair<unsigned int, unsigned int>> followers;
    for (unsigned int i = 0; i < n; ++i)
      if (records[i].owner == rank && !records[i].failed)
      {
        unsigned int leader = i;
        if (parameters.reuse_threshold > 0.)
          for (const unsigned int l : leaders)
            if (input_distance(inputs[i], inputs[l], dummy) < parameters.reuse_threshold &&
                states_alike(records[i].output, records[l].output, parameters.reuse_threshold, dummy))
            {
              leader = l;
              break;
            }
        if (leader == i)
          leaders.push_back(i);
        else
          followers.emplace_back(i, leader);
      }

    const unsigned int n_threads =
        std::max(1u, std::min<unsigned int>(parameters.threads, leaders.size()));
    const auto work = [&](const unsigned int first)
    {
      for (std::size_t k = first; k < leaders.size(); k += n_threads)
      {
        const auto start = std::chrono::steady_clock::now();
        advance_point(leaders[k], inputs[leaders[k]], dt);
        trial_cost[leaders[k]] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
    };
    std::vector<std::thread> pool;
    for (unsigned int t = 1; t < n_threads; ++t)
      pool.emplace_back(work, t);
    work(0);
    for (auto &thread : pool)
      thread.join();

    // Reuse: the follower takes the leader's output and state (its own
    // state at the step's start is kept for reject_step()).
    std::vector<double> leader_of(n, 0.);
    for (const auto &[f, l] : followers)
    {
      std::ostringstream before, leader_state;
      rves[f]->save(before);
      step_start[f] = before.str();
      rves[l]->save(leader_state);
      std::istringstream in(leader_state.str());
      rves[f]->load(in);
      advanced_this_step[f] = 1;
      trial[f]              = trial[l];
      trial[f].n_steps      = 0; // no RVE step of its own
      leader_of[f]          = l + 1.;
    }

    // Every rank learns every point's trial output (sums of one owner's values: exact).
    std::vector<double> packed(n * n_packed, 0.);
    for (unsigned int i = 0; i < n; ++i)
      if (records[i].owner == rank && !records[i].failed)
        pack(trial[i], trial_cost[i], leader_of[i], &packed[i * n_packed]);
    MPI_Allreduce(MPI_IN_PLACE, packed.data(), packed.size(), MPI_DOUBLE, MPI_SUM, communicator);
    std::vector<unsigned int> failed;
    for (unsigned int i = 0; i < n; ++i)
    {
      if (records[i].failed)
        continue;
      const std::string reason = trial[i].reason;
      unpack(&packed[i * n_packed], trial[i]);
      trial_cost[i] = packed[i * n_packed + 25];
      if (packed[i * n_packed + 26] > 0.)
        reused_points.emplace_back(i, static_cast<unsigned int>(packed[i * n_packed + 26]) - 1);
      {
        // Reasons travel only where there is one (the owner knows).
        int has = records[i].owner == rank && !reason.empty();
        MPI_Bcast(&has, 1, MPI_INT, records[i].owner, communicator);
        trial[i].reason = has ? broadcast(reason, records[i].owner, communicator) : "";
      }
      if (trial[i].status == micro::MicroStatus::failed)
        failed.push_back(i);
      else if (trial[i].reason.rfind("recovered", 0) == 0)
        retried_points.push_back(i);
    }
    return failed;
  }

  void
  RvePool::reject_step()
  {
    for (std::size_t i = 0; i < n_accepted_points && i < rves.size(); ++i)
      if (rves[i] && advanced_this_step[i])
      {
        if (!step_start[i].empty())
        {
          std::istringstream in(step_start[i]);
          rves[i]->load(in);
        }
        else
          rves[i]->restore();
        step_start[i].clear();
        advanced_this_step[i] = 0;
      }
    drop_pending_points();
  }

  void
  RvePool::mark_failed(const unsigned int id)
  {
    records[id].failed = true;
    // Its RVE stays at the step's start: it is not advanced any more.
    if (rves[id] && advanced_this_step[id])
    {
      if (!step_start[id].empty())
      {
        std::istringstream in(step_start[id]);
        rves[id]->load(in);
      }
      else
        rves[id]->restore();
    }
  }

  micro::MacroOutput
  RvePool::interpolate(const unsigned int id) const
  {
    const double gs = dummy.solid_fraction(trial_input[id].temperature_end);
    std::vector<std::pair<double, unsigned int>> candidates;
    for (unsigned int j = 0; j < records.size(); ++j)
      if (j != id && !records[j].failed && trial[j].status != micro::MicroStatus::failed &&
          trial[j].status != micro::MicroStatus::torn)
        candidates.emplace_back(std::abs(trial[j].solid_fraction - gs), j);
    if (candidates.empty())
      throw macro::SolverError("Coupling: point " + std::to_string(id) +
                               " failed and no other point answered to interpolate from");
    std::sort(candidates.begin(), candidates.end());
    candidates.resize(std::min<std::size_t>(3, candidates.size()));
    std::vector<double> sum(n_packed, 0.), one(n_packed);
    double weights = 0.;
    for (const auto &[distance, j] : candidates)
    {
      const double w = 1. / (distance + 1e-6);
      pack(trial[j], 0., 0., one.data());
      for (unsigned int k = 0; k < n_packed; ++k)
        sum[k] += w * one[k];
      weights += w;
    }
    for (double &v : sum)
      v /= weights;
    micro::MacroOutput out;
    unpack(sum.data(), out);
    out.status  = micro::MicroStatus::ok;
    out.n_steps = 0;
    out.reason  = "interpolated from point(s)";
    for (const auto &c : candidates)
      out.reason += " " + std::to_string(c.second);
    return out;
  }

  micro::MacroOutput
  RvePool::keep_history(const micro::MacroOutput &own, micro::MacroOutput interpolated)
  {
    // Only the step's response comes from the other points: a pore fraction
    // or a tear is this point's history (its pores do not close because its
    // RVE stopped answering), so it stays at the point's last own value.
    interpolated.pore_fraction = own.pore_fraction;
    if (own.status == micro::MicroStatus::torn)
    {
      interpolated.status = micro::MicroStatus::torn;
      interpolated.reason =
        own.reason.substr(0, own.reason.find("; interpolated")) + "; " + interpolated.reason;
    }
    return interpolated;
  }

  void
  RvePool::accept_step()
  {
    for (unsigned int i = 0; i < records.size(); ++i)
    {
      CoupledPoint &p = records[i];
      p.input         = trial_input[i];
      p.temperature   = trial_input[i].temperature_end;
      if (p.failed)
      {
        p.output = keep_history(p.output, interpolate(i));
        p.status = "interpolated";
        continue;
      }
      p.output = trial[i];
      p.status = micro::to_string(trial[i].status);
      p.n_rve_steps += trial[i].n_steps;
      p.cost += trial_cost[i];
      step_start[i].clear();
      advanced_this_step[i] = 0;
    }
    for (const auto &[f, l] : reused_points)
      if (records[f].status == "ok")
        records[f].status = "reused";
    n_accepted_points = records.size();
  }

  unsigned long
  RvePool::n_rve_steps() const
  {
    unsigned long n = 0;
    for (const auto &p : records)
      n += p.n_rve_steps;
    return n;
  }

  double
  RvePool::total_cost() const
  {
    double c = 0.;
    for (const auto &p : records)
      c += p.cost;
    return c;
  }

  void
  RvePool::save(std::ostream &out) const
  {
    put(out, static_cast<std::uint64_t>(records.size()));
    for (unsigned int i = 0; i < records.size(); ++i)
    {
      const CoupledPoint &p = records[i];
      put(out, p.location);
      put(out, p.start_time);
      put(out, p.owner);
      put(out, static_cast<std::uint8_t>(p.failed));
      put(out, p.input);
      std::vector<double> v(n_packed);
      pack(p.output, p.cost, 0., v.data());
      out.write(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(double));
      put_string(out, p.output.reason);
      put_string(out, p.status);
      put(out, p.temperature);
      put(out, p.n_rve_steps);
      std::ostringstream state;
      if (rves[i])
        rves[i]->save(state);
      put_string(out, state.str());
    }
  }

  void
  RvePool::load(std::istream &in)
  {
    std::uint64_t n = 0;
    get(in, n);
    if (!in || n > (1u << 24))
      throw macro::SolverError("coupling state: a corrupt number of points");
    records.assign(n, CoupledPoint());
    rves.clear();
    rves.resize(n);
    step_start.assign(n, std::string());
    advanced_this_step.assign(n, 0);
    for (unsigned int i = 0; i < n; ++i)
    {
      CoupledPoint &p = records[i];
      p.id            = i;
      std::uint8_t failed = 0;
      get(in, p.location);
      get(in, p.start_time);
      get(in, p.owner);
      get(in, failed);
      p.failed = failed != 0;
      get(in, p.input);
      std::vector<double> v(n_packed);
      in.read(reinterpret_cast<char *>(v.data()), v.size() * sizeof(double));
      unpack(v.data(), p.output);
      p.cost          = v[25];
      p.output.reason = get_string(in);
      p.status        = get_string(in);
      get(in, p.temperature);
      get(in, p.n_rve_steps);
      const std::string state = get_string(in);
      if (!in)
        throw macro::SolverError("coupling state: the file is truncated at point " +
                                 std::to_string(i));
      if (p.owner == rank)
      {
        if (state.empty())
          throw macro::SolverError("coupling state: point " + std::to_string(i) +
                                   " has no RVE state on its rank " + std::to_string(rank));
        rves[i] = make(p);
        std::istringstream rve_in(state);
        rves[i]->load(rve_in);
      }
    }
    n_accepted_points = n;
    trial.assign(n, micro::MacroOutput());
  }
} // namespace hottear::coupling
