#pragma once

#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <macro/mechanics/staggered_casting.h>
#include <macro/output/output_extension.h>

#include <vector>

namespace hottear::macro
{
  /**
   * The mechanics', feeding's and criteria's part of the output, written by
   * ThermalOutput into the same files (docs/macro.md, "Mechanics output"):
   *  - fields: displacement (nodal, m); per cell the means of stress (Pa),
   *    strain, strain rate (1/s) components, von Mises stress, accumulated
   *    brittle-range strain, equivalent viscoplastic strain, coherent flag;
   *    nodal liquid pressure, pressure drop, cavitation margin (Pa), feeding
   *    state, RDG critical strain rate (1/s), CSC;
   *  - probes.csv columns per probe: strain rate xx, yy, xy (and zz, xz, yz
   *    in 3-D) from the velocity gradient at the point, liquid pressure and
   *    cavitation margin (Pa), RDG critical strain rate, brittle-range
   *    strain and stress xx, yy of the cell, CSC (nearest node).
   * References @p casting, which must outlive it.
   */
  template <int dim> class MechanicsOutput : public OutputExtension<dim>
  {
  public:
    explicit MechanicsOutput(const StaggeredCasting<dim> &casting);

    std::string
    probe_columns(const unsigned int probe) const override;

    std::vector<std::vector<double>>
    probe_values() const override;

    void
    add_fields(dealii::DataOut<dim> &data_out) const override;

  private:
    /** Probes located on the thermal DoFHandler: owning rank's cell and reference point. */
    struct Probe
    {
      bool found_here = false;
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      dealii::Point<dim> reference_point;
    };

    const StaggeredCasting<dim> &casting;
    std::vector<Probe> probes;
    /** Field storage kept alive between add_fields() and the writer's build_patches(). */
    mutable std::vector<dealii::TrilinosWrappers::MPI::Vector> nodal_fields;
    mutable std::vector<dealii::Vector<float>> cell_fields;
  };
} // namespace hottear::macro
