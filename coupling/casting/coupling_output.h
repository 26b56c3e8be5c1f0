#pragma once

#include <coupling/casting/coupled_casting.h>

#include <functional>
#include <map>
#include <iosfwd>
#include <string>
#include <vector>

namespace hottear::coupling
{
  /**
   * The coupled run's own outputs (docs/coupling.md, "Outputs"), written by
   * rank 0 beside the casting's fields:
   *  - points.csv: one row per point per output step (the columns);
   *  - events.csv: time_s,point,reason,action;
   *  - risk.pvd + risk-NNNNN.vtu: the points as a VTK point cloud with the
   *    hot-tear risk, pore fraction, cavitation margin and, side by side,
   *    the classical criteria at the same points (brittle-range strain, CSC);
   *  - summary.json with critical_point (which, when, why).
   * Every file is rewritten whole (atomically) at each output step from the
   * rows kept here, so a resumed run's files equal the uninterrupted run's.
   */
  template <int dim> class CouplingOutput
  {
  public:
    using FilePath = std::function<std::string(const std::string &file_name)>;

    CouplingOutput(const CoupledCasting<dim> &coupled, const FilePath &file, const bool root);

    /** Rows and the risk field at @p time (s). */
    void
    write_step(const double time);

    /** summary.json. @p wall_seconds: the run's wall time. */
    void
    write_summary(const double end_time, const double wall_seconds) const;

    /** The critical point as a JSON object (or null). */
    std::string
    critical_point_json() const;

    /** critical_point's id, time and status as top-level summary keys (",\n  ..."). */
    std::string
    critical_point_flat() const;

    /** A line for the terminal: the critical point so far. */
    std::string
    critical_point_text() const;

    void
    save(std::ostream &out) const;
    void
    load(std::istream &in);

  private:
    void
    write_tables() const;
    void
    write_risk(const double time);

    /** The path of @p name, registered with the run's directory once. */
    std::string
    file(const std::string &name) const;

    const CoupledCasting<dim> &coupled;
    FilePath register_file;
    mutable std::map<std::string, std::string> paths;
    bool root;
    std::vector<std::string> rows;
    std::vector<std::pair<double, std::string>> risk_files;
  };
} // namespace hottear::coupling
