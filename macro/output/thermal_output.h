#pragma once

#include <macro/output/output_extension.h>
#include <macro/thermal/thermal_model.h>

#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace hottear::macro
{
  /**
   * Writes what a thermal casting run produces, one row or one field file per
   * output step (use write_step() as the model's observer):
   *  - fields-NNNNN.pvtu (+ one .vtu per rank) and fields.pvd: T, g_s, cooling
   *    rate, liquidus/solidus crossing times, local solidification time
   *    (nodal); |grad T| and isotherm velocity (per cell); material id, rank;
   *  - solidification_time.pvtu at the end: the solidification time map;
   *  - probes.csv, front.csv (slab only), statistics.csv (SUNDIALS counters),
   *    energy.csv (enthalpy change, heat received, imbalance).
   * CSV files are written as NAME.partial and renamed by finish(); if
   * finish() is never reached the partial files are removed.
   *
   * @p file_path maps a file name to the path to write (the driver registers
   * the file with its output directory there); it is called on every rank for
   * the files that rank writes.
   */
  template <int dim> class ThermalOutput
  {
  public:
    using FilePath = std::function<std::string(const std::string &file_name)>;

    /**
     * Opens the CSV files (headers written), or with @p resume leaves them for
     * load() to take up where a checkpoint left them. @p extension (optional,
     * must outlive the writer) adds fields and probe columns (the mechanics).
     */
    ThermalOutput(const ThermalModel<dim> &model,
                  const FilePath &file_path,
                  const bool resume                      = false,
                  const OutputExtension<dim> *extension = nullptr);
    ~ThermalOutput();

    /**
     * The writer's part of a checkpoint: step counter, initial enthalpy, the
     * .pvd records and the length of every CSV file (all flushed).
     */
    void
    save(std::ostream &out) const;
    /**
     * Takes up a checkpoint: every CSV file (NAME.partial, or NAME of a run
     * that finished) is truncated back to its length at the checkpoint and
     * continued, so that rows after the checkpoint time are written once.
     */
    void
    load(std::istream &in);

    void
    write_step(const ThermalModel<dim> &model);

    /** Writes fields.pvd and the solidification time map, renames the CSVs. */
    void
    finish(const ThermalModel<dim> &model);

  private:
    void
    write_fields(const ThermalModel<dim> &model, const std::string &base, const bool final_map);

    struct CsvFile
    {
      std::string path;
      std::ofstream stream;
    };
    /** Registers the file; opens it (header written) unless resuming. */
    void
    open_csv(const std::string &name, const std::string &header);

    FilePath file_path;
    const OutputExtension<dim> *extension;
    bool is_root;
    bool resume;
    bool finished           = false;
    unsigned int step       = 0;
    double initial_enthalpy = 0.;
    std::vector<std::pair<double, std::string>> pvd_records;
    std::vector<std::unique_ptr<CsvFile>> csv_files;
    CsvFile *probes = nullptr, *front = nullptr, *statistics = nullptr, *energy = nullptr;
  };
} // namespace hottear::macro
