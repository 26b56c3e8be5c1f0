#include <micro/output/curve_plot.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <coupling/rve/rve_plots.h>
#include <coupling/rve/tension_steps.h>

namespace hottear::coupling
{
  void
  write_tension_plots(const std::vector<TensionCurve> &runs, OutputDirectory &output)
  {
    std::vector<micro::PlotCurve> stress, suction;
    for (const TensionCurve &run : runs)
    {
      const std::string feeding = run.ideal_feeding ? "ideal feeding" : "no feeding";
      const std::string colour  = run.ideal_feeding ? "#1f4e9e" : "#c0392b";
      micro::PlotCurve s, pc, lowest;
      // The effective stress: with P_0 = -120 kPa the total one is 1.2e5 Pa
      // of hydrostatic suction above a signal of a few hundred Pa.
      s.label      = "effective stress_xx, " + feeding;
      pc.label     = "I/h of the widest film (-p_c,max), " + feeding;
      lowest.label = "largest suction -p_min, " + feeding;
      s.colour = pc.colour = lowest.colour = colour;
      lowest.dash                          = "6,4";
      for (const micro::TensionRecord &r : run.history)
      {
        s.x.push_back(100 * r.strain);
        s.y.push_back(r.effective_stress_xx);
        pc.x.push_back(100 * r.strain);
        pc.y.push_back(-r.widest_cavitation_pressure / 1e3);
        lowest.x.push_back(100 * r.strain);
        lowest.y.push_back(-r.min_pressure / 1e3);
      }
      stress.push_back(s);
      suction.push_back(pc);
      suction.push_back(lowest);
    }
    micro::PlotOptions options;
    options.log_y         = micro::spans_decades(stress);
    const std::string svg = output.file("stress_strain.svg");
    micro::write_curve_svg(stress,
                           "strain (%)",
                           "effective stress_xx = stress_xx + P_0 (Pa)",
                           "Tension test: force through the pulled side per length, + P_0",
                           svg,
                           options);
    try_png(svg, output.file("stress_strain.png"));
    options.log_y        = micro::spans_decades(suction);
    const std::string pc = output.file("cavitation_pressure.svg");
    micro::write_curve_svg(suction,
                           "strain (%)",
                           "suction (kPa)",
                           "Cavitation: possible where -p_min exceeds I/h of the widest film",
                           pc,
                           options);
    try_png(pc, output.file("cavitation_pressure.png"));
  }

  void
  write_solidification_plots(const std::vector<micro::SolidificationRecord> &history,
                             const bool with_permeability,
                             const unsigned n_grains,
                             OutputDirectory &output)
  {
    micro::PlotCurve clusters, largest, isolated, K_xx, K_yy;
    clusters.label = "clusters / grains";
    largest.label  = "largest cluster / grains";
    isolated.label = "isolated liquid channels / liquid channels";
    K_xx.label     = "K_xx";
    K_yy.label     = "K_yy";
    largest.colour = K_yy.colour = "#c0392b";
    isolated.colour              = "#27864a";
    // Coalescence happens late: the cluster chart starts 0.02 below the first bridge.
    double first_bridge = 0;
    for (const micro::SolidificationRecord &r : history)
      if (r.n_bridges > 0)
      {
        first_bridge = r.solid_fraction;
        break;
      }
    const double start = std::max(0., std::floor(100 * (first_bridge - 0.02)) / 100);
    for (const micro::SolidificationRecord &r : history)
    {
      K_xx.x.push_back(r.solid_fraction);
      K_yy.x.push_back(r.solid_fraction);
      K_xx.y.push_back(r.K_xx);
      K_yy.y.push_back(r.K_yy);
      if (r.solid_fraction < start)
        continue;
      for (micro::PlotCurve *c : { &clusters, &largest, &isolated })
        c->x.push_back(r.solid_fraction);
      clusters.y.push_back(static_cast<double>(r.percolation.n_clusters) / n_grains);
      largest.y.push_back(r.percolation.largest_cluster_fraction);
      isolated.y.push_back(r.percolation.isolated_channel_fraction);
    }
    const std::string svg = output.file("clusters_solid_fraction.svg");
    micro::write_curve_svg({ clusters, largest, isolated },
                           "solid fraction g_s (-)",
                           "fraction (-)",
                           "Coalescence: clusters of bridged grains and isolated liquid",
                           svg);
    try_png(svg, output.file("clusters_solid_fraction.png"));
    if (!with_permeability)
      return;
    micro::PlotOptions options;
    options.log_y            = micro::spans_decades({ K_xx, K_yy });
    const std::string k_file = output.file("permeability_solid_fraction.svg");
    micro::write_curve_svg({ K_xx, K_yy },
                           "solid fraction g_s (-)",
                           "permeability K (m² per unit depth)",
                           "Permeability along the cooling path (grains fixed)",
                           k_file,
                           options);
    try_png(k_file, output.file("permeability_solid_fraction.png"));
  }

} // namespace hottear::coupling
