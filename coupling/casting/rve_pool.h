#pragma once

#include <mpi.h>

#include <micro/rve/micro_model.h>

#include <coupling/casting/coupling_parameters.h>
#include <coupling/casting/dummy_rve.h>

#include <array>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace hottear::coupling
{
  /** One macroscopic point with an RVE, from its first call to its last (same record on every rank). */
  struct CoupledPoint
  {
    /** Index in selection order (the `point` column). */
    unsigned int id = 0;
    /** m */
    std::array<double, 3> location{ { 0., 0., 0. } };
    /** s: when its RVE was created. */
    double start_time = 0.;
    /** The rank that holds its RVE. */
    unsigned int owner = 0;
    /** Failed for good: its output is interpolated from similar points and flagged. */
    bool failed = false;
    /** The input and output of its last accepted step. */
    micro::MacroInput input;
    micro::MacroOutput output;
    /** "ok", "locked", "torn", "interpolated", "reused" (points.csv's status). */
    std::string status = "ok";
    /** T at the end of the last accepted step: the next step's start temperature (K). */
    double temperature = 0.;
    /** Micro steps and wall seconds spent in its RVE so far. */
    unsigned long n_rve_steps = 0;
    double cost = 0.;
  };

  /**
   * The RVEs of the coupled run: one per CoupledPoint, distributed over the
   * ranks of @p communicator (a new point goes to the rank with the least
   * measured cost) and, on each rank, over Coupling/Threads threads. An
   * RVE's result does not depend on where it runs: each one sees only its
   * own point's inputs (docs/coupling.md, "Distribution").
   *
   * A step is tried with advance(), then either accept_step() or
   * reject_step() (every RVE back to the step's start: a macro cut or a
   * two-way iteration). A failed advance is retried in Coupling/Retry
   * sub-steps before it is reported.
   */
  class RvePool
  {
  public:
    RvePool(const CouplingParameters &parameters,
            const DummyRve::Settings &dummy,
            const MPI_Comm communicator);

    /** Adds a point at @p location whose RVE starts at @p time with temperature @p temperature. */
    void
    add_point(const std::array<double, 3> &location, const double time, const double temperature);

    /** Keeps the points added so far without a step (the list points at the start). */
    void
    accept_points()
    {
      n_accepted_points = records.size();
    }

    /** Drops the points added after the last accept_step() (a rejected step's new points). */
    void
    drop_pending_points();

    /**
     * Advances every active point's RVE over the step @p dt (s)
     * under @p inputs (one per point, the same on every rank; the start
     * temperature is filled in here). Collective. Returns the ids of the
     * points whose RVE failed even in sub-steps (same on all ranks); the
     * trial outputs are in trial_output().
     */
    std::vector<unsigned int>
    advance(std::vector<micro::MacroInput> inputs, const double dt);

    /** Every RVE advanced by the last advance() back to the step's start. */
    void
    reject_step();

    /** Makes the trial outputs the points' state; failed points get @p interpolated ones. */
    void
    accept_step();

    /** Marks @p id failed for good; its output is filled from similar points at accept_step(). */
    void
    mark_failed(const unsigned int id);

    const std::vector<CoupledPoint> &
    points() const
    {
      return records;
    }
    const micro::MacroOutput &
    trial_output(const unsigned int id) const
    {
      return trial[id];
    }
    /** Points that used a sub-step retry in the last advance(). */
    const std::vector<unsigned int> &
    retried() const
    {
      return retried_points;
    }
    /** Points that took a similar point's solve in the last advance() (reuse). */
    const std::vector<std::pair<unsigned int, unsigned int>> &
    reused() const
    {
      return reused_points;
    }
    unsigned long
    n_rve_steps() const;
    double
    total_cost() const;

    /** Every point record and this rank's RVE states, binary (a checkpoint). */
    void
    save(std::ostream &out) const;
    /** Reads what save() wrote (same parameters and ranks), making the RVEs again. */
    void
    load(std::istream &in);

  private:
    /** Advances one owned point with retries; fills trial[id]; returns false if it still failed. */
    bool
    advance_point(const unsigned int id, const micro::MacroInput &input, const double dt);
    /** Output of a failed point from the up to three ok points nearest in g_s. */
    micro::MacroOutput
    interpolate(const unsigned int id) const;

    /**
     * @p interpolated (the step's response from similar points) with the
     * history of the point's own last output @p own kept: its pore fraction
     * and, if it had torn, its torn status and reason.
     */
    static micro::MacroOutput
    keep_history(const micro::MacroOutput &own, micro::MacroOutput interpolated);
    std::unique_ptr<micro::MicroModel>
    make(const CoupledPoint &point) const;

    CouplingParameters parameters;
    DummyRve::Settings dummy;
    MPI_Comm communicator;
    unsigned int rank = 0, n_ranks = 1;
    std::vector<CoupledPoint> records;
    /** RVEs of this rank's points (null elsewhere). */
    std::vector<std::unique_ptr<micro::MicroModel>> rves;
    /** The state at the step's start when more than one advance was taken (retry), else empty. */
    std::vector<std::string> step_start;
    std::vector<char> advanced_this_step;
    std::vector<micro::MacroOutput> trial;
    std::vector<micro::MacroInput> trial_input;
    std::vector<double> trial_cost;
    std::vector<unsigned int> retried_points;
    std::vector<std::pair<unsigned int, unsigned int>> reused_points;
    std::size_t n_accepted_points = 0;
  };
} // namespace hottear::coupling
