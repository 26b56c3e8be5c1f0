#pragma once

// ParaView files of the steps of a loaded RVE: grains and channels as two
// VTU files per step, and the PVD collection of a series.

#include <micro/output/step_pictures.h>

#include <string>
#include <utility>
#include <vector>

namespace hottear::micro
{
  /**
   * VTU (ParaView) of the grains of one step: one polygon per grain's solid
   * at its displaced position, cell data grain_id, cluster_id (clusters
   * numbered from 0 by their smallest grain), cluster_size, orientation_rad,
   * velocity_m_per_s and displacement_m.
   */
  void
  write_step_grains_vtu(const StepView &view, const std::string &file_name);

  /**
   * VTU (ParaView) of the channels of one step: one line per channel along
   * its displaced centre line. Cell data channel_id, grain_a, grain_b,
   * flux_m2_per_s (channel_flow, from vertex i to j), flow_m2_per_s (that
   * flux along the tangent, a vector for glyphs), force_N_per_m and
   * normal_force_N_per_m (channel_force, traction positive), half_width_m,
   * pressure_Pa (mean of the two ends), pore and bridged (0/1); point data
   * pressure_Pa at the two ends.
   */
  void
  write_step_channels_vtu(const StepView &view, const std::string &file_name);

  /**
   * A ParaView collection (.pvd) of step files, one dataset (or several
   * parts: grains, channels) per step: add() every saved step, write()
   * rewrites the collection atomically (after every step, so an interrupted
   * run still has a readable series).
   */
  class PvdSeries
  {
  public:
    /** @p parts relative to the .pvd's directory; @p time is ParaView's time value of the step. */
    void
    add(double time, const std::vector<std::string> &parts);

    void
    write(const std::string &file_name) const;

    std::size_t
    size() const
    {
      return steps.size();
    }

  private:
    std::vector<std::pair<double, std::vector<std::string>>> steps;
  };
} // namespace hottear::micro
