#include <micro/base/binary_io.h>
#include <micro/output/atomic_file.h>
#include <micro/rve/granular_rve.h>

#include <coupling/rve/macro_run.h>
#include <coupling/scene/json_text.h>
#include <coupling/scene/scene_io.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace hottear::coupling
{
  micro::GranularRveParameters
  granular_rve_parameters(const RveScene &scene)
  {
    micro::GranularRveParameters p;
    p.nuclei    = scene.random_nuclei;
    p.mechanics = scene.mechanics;
    if (scene.model == "uniform")
    {
      p.solidify       = false;
      p.solid_fraction = scene.solid_fraction;
    }
    else
    {
      p.solidify              = true;
      p.solidification        = scene.solidification;
      p.solidification.model  = scene.model == "scheil" ? micro::SolidificationModel::scheil :
                                scene.model == "lever"  ? micro::SolidificationModel::lever :
                                                          micro::SolidificationModel::back_diffusion;
      p.target_solid_fraction = scene.solid_fraction;
      p.cooling_rate          = scene.cooling.cooling_rate;
      p.temperature_step      = scene.cooling.temperature_step;
      p.solidify_during_load  = scene.solidify_during_load;
    }
    p.feeding = scene.tension.ideal_feeding ? micro::MacroFeeding::drained : micro::MacroFeeding::undrained;
    p.supply  = scene.macro.supply == "per-vertex" ? micro::SupplyRule::per_vertex : micro::SupplyRule::liquid_area;
    p.steps          = scene.steps;
    p.nucleate_pores = scene.tension.cavitation;
    return p;
  }

  std::vector<std::pair<std::string, std::string>>
  run_macro(const RveScene &scene, OutputDirectory &output)
  {
    micro::GranularRve rve(granular_rve_parameters(scene));
    if (!scene.macro.initial_state.empty())
    {
      std::ifstream in(scene.macro.initial_state, std::ios::binary);
      if (!in)
        throw SceneError("Load/Initial state = " + scene.macro.initial_state +
                         ": the file cannot be opened for reading.");
      try
      {
        rve.load(in, scene.macro.initial_state);
      }
      catch (const micro::BinaryFormatError &e)
      {
        throw SceneError(std::string("Load/Initial state = ") + e.what());
      }
    }
    const std::array<double, 3> &d = scene.macro.strain_rate;
    double rate = std::sqrt(d[0] * d[0] + d[1] * d[1] + 2 * d[2] * d[2]);
    if (!scene.tension.ideal_feeding)
    {
      // Undrained: the deviatoric part only.
      const double m = 0.5 * (d[0] - d[1]);
      rate           = std::sqrt(2 * m * m + 2 * d[2] * d[2]);
    }
    const double dt         = scene.macro.strain_increment / rate;
    const double t_final    = scene.tension.final_strain / rate;
    const double t_begin    = rve.time();
    const double cooling    = scene.solidify_during_load ? scene.cooling.cooling_rate : 0.;
    std::cout << "*** Macro load: D = (" << d[0] << ", " << d[1] << ", " << d[2] << ") 1/s, P = "
              << scene.tension.pressure << " Pa, "
              << (scene.tension.ideal_feeding ? "drained" : "undrained") << ", to |D| t = "
              << scene.tension.final_strain << " in steps of " << scene.macro.strain_increment << "\n";

    micro::AtomicFile history(output.file("history.csv"));
    auto &out = history.stream();
    out.precision(15);
    out << "time_s,strain,stress_xx_Pa,stress_yy_Pa,stress_xy_Pa,effective_stress_xx_Pa,"
           "effective_stress_yy_Pa,effective_stress_xy_Pa";
    for (const char *r : { "xx", "yy", "xy" })
      for (const char *c : { "xx", "yy", "xy" })
        out << ",tangent_" << r << "_" << c << "_Pa_s";
    out << ",liquid_supply_m2_s,K_xx_m2,K_yy_m2,K_xy_m2,cavitation_margin_Pa,pore_fraction,"
           "solid_fraction,dissipation_W_m2,micro_steps,status\n";
    micro::MacroOutput last;
    micro::MacroInput input;
    input.strain_rate     = d;
    input.liquid_pressure = scene.tension.pressure;
    unsigned n_macro = 0, n_micro = 0;
    double t = t_begin;
    while (t < t_begin + t_final * (1 - 1e-12))
    {
      const double step       = std::min(dt, t_begin + t_final - t);
      input.temperature_start = rve.temperature();
      input.temperature_end   = input.temperature_start + cooling * step;
      last                    = rve.advance(input, step);
      t                       = rve.time();
      ++n_macro;
      n_micro += last.n_steps;
      out << t << "," << rate * (t - t_begin);
      for (const double s : last.stress)
        out << "," << s;
      for (const double s : last.effective_stress)
        out << "," << s;
      for (const auto &row : last.tangent)
        for (const double v : row)
          out << "," << v;
      out << "," << last.liquid_supply << "," << last.permeability[0] << "," << last.permeability[1]
          << "," << last.permeability[2] << "," << last.cavitation_margin << "," << last.pore_fraction
          << "," << last.solid_fraction << "," << last.dissipation << "," << last.n_steps << ","
          << micro::to_string(last.status) << "\n";
      if (last.status != micro::MicroStatus::ok)
      {
        std::cout << "    the RVE stopped (" << micro::to_string(last.status) << "): " << last.reason << "\n";
        break;
      }
    }
    history.commit();
    // A failed RVE has no result: its zeros must not read as one.
    if (last.status == micro::MicroStatus::failed)
    {
      std::ostringstream m;
      m << "Load/Case = macro: the RVE failed in macro step " << n_macro << " (t = " << t
        << " s, |D| t = " << rate * (t - t_begin) << "): " << last.reason;
      throw std::runtime_error(m.str());
    }
    std::cout << "    " << n_macro << " macro steps, " << n_micro << " micro steps to |D| t = "
              << rate * (t - t_begin) << ": sigma'_xx = " << last.effective_stress[0] << " Pa\n";
    if (!scene.macro.state_file.empty())
    {
      micro::AtomicFile state(output.file(scene.macro.state_file));
      rve.save(state.stream());
      state.commit();
    }
    std::string tangent = "[";
    for (unsigned r = 0; r < 3; ++r)
    {
      tangent += r ? ", [" : "[";
      for (unsigned c = 0; c < 3; ++c)
        tangent += (c ? ", " : "") + json_number(last.tangent[r][c]);
      tangent += "]";
    }
    tangent += "]";
    return { { "macro_status", json_string(micro::to_string(last.status)) },
             { "macro_reason", json_string(last.reason) },
             { "final_strain", json_number(rate * (t - t_begin)) },
             { "n_macro_steps", std::to_string(n_macro) },
             { "n_steps", std::to_string(n_micro) },
             { "stress_xx_Pa", json_number(last.stress[0]) },
             { "stress_yy_Pa", json_number(last.stress[1]) },
             { "stress_xy_Pa", json_number(last.stress[2]) },
             { "effective_stress_xx_Pa", json_number(last.effective_stress[0]) },
             { "effective_stress_yy_Pa", json_number(last.effective_stress[1]) },
             { "effective_stress_xy_Pa", json_number(last.effective_stress[2]) },
             { "tangent_Pa_s", tangent },
             { "liquid_supply_m2_s", json_number(last.liquid_supply) },
             { "K_xx_m2", json_number(last.permeability[0]) },
             { "K_yy_m2", json_number(last.permeability[1]) },
             { "K_xy_m2", json_number(last.permeability[2]) },
             { "cavitation_margin_Pa", json_number(last.cavitation_margin) },
             { "pore_fraction", json_number(last.pore_fraction) },
             { "dissipation_W_m2", json_number(last.dissipation) } };
  }
} // namespace hottear::coupling
