#pragma once

// The whole observable result of a run as text lines, doubles in
// hexadecimal (every bit): equal digests mean bit-identical runs.

#include <micro/mechanics/step_record.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace hottear::micro::testing
{
  /** Exact text of a double (hexadecimal: every bit). */
  inline std::string
  hex(const double x)
  {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%a", x);
    return buffer;
  }

  /** One line per record field, event and grain: the whole observable result. */
  inline std::vector<std::string>
  digest(const std::string &name, const TensionResult &r)
  {
    std::vector<std::string> lines;
    const auto add = [&](const std::string &what) { lines.push_back(name + " " + what); };
    add("status " + std::string(status_name(r.status)) + " ended_early " +
        std::to_string(r.ended_early) + " reason " + r.end_reason);
    add("torn_strain " + hex(r.torn_strain));
    add("steps " + std::to_string(r.n_steps) + " rejected " + std::to_string(r.n_rejected) +
        " located " + std::to_string(r.n_located) + " solves " + std::to_string(r.n_solves));
    add("max_film_loss " + hex(r.max_film_loss) + " max_closure_error " + hex(r.max_closure_error));
    const auto events = [&](const char *what, const std::vector<std::pair<unsigned, double>> &e)
    {
      for (const auto &[c, strain] : e)
        add(std::string(what) + " " + std::to_string(c) + " " + hex(strain));
    };
    events("closure", r.closures);
    events("held", r.held);
    events("slid", r.slid_faces);
    events("pore", r.pores);
    for (std::size_t k = 0; k < r.history.size(); ++k)
    {
      const TensionRecord &h = r.history[k];
      std::ostringstream s;
      s << "record " << k;
      for (const double x : { h.time,
                              h.strain,
                              h.stress_xx,
                              h.stress_yy,
                              h.stress_xy,
                              h.effective_stress_xx,
                              h.effective_stress_yy,
                              h.effective_stress_xy,
                              h.right_length,
                              h.bottom_length,
                              h.min_pressure,
                              h.max_pressure,
                              h.widest_cavitation_pressure,
                              h.pore_area,
                              h.dissipation,
                              h.liquid_area,
                              h.feeding_rate,
                              h.backward_error,
                              h.mass_imbalance,
                              h.force_imbalance,
                              h.solid_fraction,
                              h.temperature })
        s << ' ' << hex(x);
      for (const unsigned n : { h.n_clusters,
                                h.n_bridges,
                                h.n_held,
                                h.n_slid_faces,
                                h.n_steps,
                                h.n_cavitating,
                                h.n_pores })
        s << ' ' << n;
      add(s.str());
    }
    for (std::size_t g = 0; g < r.final_state.displacement.size(); ++g)
      add("u " + std::to_string(g) + " " + hex(r.final_state.displacement[g].x()) + " " +
          hex(r.final_state.displacement[g].y()));
    std::string bridged;
    for (const char b : r.final_state.bridged)
      bridged += b ? '1' : '0';
    add("bridged " + bridged);
    return lines;
  }

} // namespace hottear::micro::testing
