#pragma once

#include <deal.II/numerics/data_out.h>

#include <string>
#include <vector>

namespace hottear::macro
{
  /**
   * More fields and probe columns for ThermalOutput: how the mechanics,
   * feeding and criteria (MechanicsOutput) write into the same fields-NNNNN
   * files and the same probes.csv rows as the thermal model.
   */
  template <int dim> class OutputExtension
  {
  public:
    virtual ~OutputExtension() = default;

    /** The extra header columns of probe @p probe, each preceded by ','. */
    virtual std::string
    probe_columns(const unsigned int probe) const = 0;

    /** The values of those columns for every probe (collective; same on all ranks). */
    virtual std::vector<std::vector<double>>
    probe_values() const = 0;

    /**
     * Adds the extension's fields to @p data_out, attached to the thermal
     * DoFHandler; the vectors must stay alive (held by the extension) until
     * the next call.
     */
    virtual void
    add_fields(dealii::DataOut<dim> &data_out) const = 0;
  };
} // namespace hottear::macro
