#include <macro/base/exceptions.h>
#include <micro/output/atomic_file.h>

#include <coupling/casting/coupling_output.h>
#include <coupling/scene/json_text.h>

#include <cstdint>
#include <iomanip>
#include <istream>
#include <ostream>
#include <sstream>

namespace hottear::coupling
{
  namespace
  {
    const char *points_header =
        "time_s,point,x_m,y_m,solid_fraction,temperature_K,strain_rate_xx_1_s,"
        "strain_rate_yy_1_s,strain_rate_xy_1_s,liquid_pressure_Pa,stress_xx_Pa,stress_yy_Pa,"
        "stress_xy_Pa,K_xx_m2,K_yy_m2,cavitation_margin_Pa,pore_fraction,status";

    /** A CSV field: quoted when it holds a comma or a quote. */
    std::string
    csv_text(const std::string &text)
    {
      if (text.find_first_of(",\"\n") == std::string::npos)
        return text;
      std::string q = "\"";
      for (const char c : text)
        q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
      return q + "\"";
    }

    double
    status_code(const std::string &status)
    {
      return status == "ok" ? 0. : status == "locked" ? 1. : status == "torn" ? 2. :
             status == "reused" ? 4. : 3.;
    }
  } // namespace

  template <int dim>
  CouplingOutput<dim>::CouplingOutput(const CoupledCasting<dim> &coupled,
                                      const FilePath &file,
                                      const bool root)
      : coupled(coupled), register_file(file), root(root)
  {
  }

  template <int dim>
  std::string
  CouplingOutput<dim>::file(const std::string &name) const
  {
    auto it = paths.find(name);
    if (it == paths.end())
      it = paths.emplace(name, register_file(name)).first;
    return it->second;
  }

  template <int dim>
  void
  CouplingOutput<dim>::write_step(const double time)
  {
    const auto &points = coupled.points();
    const auto &values = coupled.point_values();
    for (unsigned int i = 0; i < points.size(); ++i)
    {
      const CoupledPoint &p = points[i];
      const PointValues &v  = values[i];
      std::ostringstream row;
      row << std::setprecision(12) << time << ',' << i << ',' << p.location[0] << ','
          << p.location[1] << ',' << v.solid_fraction << ',' << v.temperature << ','
          << v.strain_rate[0] << ',' << v.strain_rate[1] << ',' << v.strain_rate[2] << ','
          << v.liquid_pressure << ',' << p.output.stress[0] << ',' << p.output.stress[1] << ','
          << p.output.stress[2] << ',' << p.output.permeability[0] << ','
          << p.output.permeability[1] << ',' << p.output.cavitation_margin << ','
          << p.output.pore_fraction << ',' << p.status;
      rows.push_back(row.str());
    }
    if (!root)
      return;
    write_tables();
    write_risk(time);
  }

  template <int dim>
  void
  CouplingOutput<dim>::write_tables() const
  {
    micro::AtomicFile points(file("points.csv"));
    points.stream() << points_header << '\n';
    for (const auto &row : rows)
      points.stream() << row << '\n';
    points.commit();
    micro::AtomicFile events(file("events.csv"));
    events.stream() << "time_s,point,reason,action\n" << std::setprecision(12);
    for (const auto &e : coupled.events())
      events.stream() << e.time << ',' << e.point << ',' << csv_text(e.reason) << ','
                      << csv_text(e.action) << '\n';
    events.commit();
  }

  template <int dim>
  void
  CouplingOutput<dim>::write_risk(const double time)
  {
    std::ostringstream name;
    name << "risk-" << std::setw(5) << std::setfill('0') << risk_files.size() << ".vtu";
    const auto &points = coupled.points();
    const auto &values = coupled.point_values();
    const std::size_t n = points.size();
    micro::AtomicFile vtu(file(name.str()));
    auto &out = vtu.stream();
    out << std::setprecision(12)
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
           "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
        << n << "\" NumberOfCells=\"" << n << "\">\n<Points>\n"
        << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto &p : points)
      out << p.location[0] << ' ' << p.location[1] << ' ' << p.location[2] << '\n';
    out << "</DataArray>\n</Points>\n<Cells>\n"
           "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << i << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << i + 1 << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << "1\n";
    out << "</DataArray>\n</Cells>\n<PointData Scalars=\"hot_tear_risk\">\n";
    const auto array = [&](const std::string &label, const std::function<double(unsigned int)> &f)
    {
      out << "<DataArray type=\"Float64\" Name=\"" << label << "\" format=\"ascii\">\n";
      for (unsigned int i = 0; i < n; ++i)
        out << f(i) << '\n';
      out << "</DataArray>\n";
    };
    array("hot_tear_risk", [&](unsigned int i) { return coupled.risk(i); });
    array("pore_fraction", [&](unsigned int i) { return points[i].output.pore_fraction; });
    array("cavitation_margin_Pa", [&](unsigned int i) { return points[i].output.cavitation_margin; });
    array("solid_fraction", [&](unsigned int i) { return values[i].solid_fraction; });
    array("brittle_range_strain", [&](unsigned int i) { return values[i].brittle_strain; });
    array("csc", [&](unsigned int i) { return values[i].csc; });
    array("effective_stress_xx_Pa", [&](unsigned int i) { return points[i].output.effective_stress[0]; });
    array("effective_stress_yy_Pa", [&](unsigned int i) { return points[i].output.effective_stress[1]; });
    array("status", [&](unsigned int i) { return status_code(points[i].status); });
    array("point", [&](unsigned int i) { return i; });
    out << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    vtu.commit();
    risk_files.emplace_back(time, name.str());
    micro::AtomicFile pvd(file("risk.pvd"));
    pvd.stream() << std::setprecision(12)
                 << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                    "<Collection>\n";
    for (const auto &[t, f] : risk_files)
      pvd.stream() << "<DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f
                   << "\"/>\n";
    pvd.stream() << "</Collection>\n</VTKFile>\n";
    pvd.commit();
  }

  template <int dim>
  std::string
  CouplingOutput<dim>::critical_point_json() const
  {
    const auto &points = coupled.points();
    const auto &risks  = coupled.risk_histories();
    if (points.empty())
      return "null";
    // The first point that tore; else the highest risk; else the lowest margin.
    int best = -1;
    std::string why;
    double when = -1.;
    for (unsigned int i = 0; i < points.size(); ++i)
      if (risks[i].torn_time >= 0. && (best < 0 || risks[i].torn_time < risks[best].torn_time))
        best = i;
    if (best >= 0)
    {
      when = risks[best].torn_time;
      why  = "torn (" + risks[best].torn_reason + ")";
    }
    else
    {
      for (unsigned int i = 0; i < points.size(); ++i)
        if (coupled.risk(i) > 0. && (best < 0 || coupled.risk(i) > coupled.risk(best)))
          best = i;
      if (best >= 0)
      {
        when = risks[best].first_pore_time;
        std::ostringstream s;
        s << "highest hot-tear risk " << coupled.risk(best) << " (pore fraction "
          << points[best].output.pore_fraction << "; pores since this time, margin <= 0)";
        why = s.str();
      }
      else
      {
        best = 0;
        for (unsigned int i = 1; i < points.size(); ++i)
          if (risks[i].lowest_margin < risks[best].lowest_margin)
            best = i;
        when = risks[best].lowest_margin_time;
        std::ostringstream s;
        s << "no pores anywhere; lowest cavitation margin " << risks[best].lowest_margin
          << " Pa";
        why = s.str();
      }
    }
    const CoupledPoint &p = points[best];
    std::ostringstream j;
    j << "{\"point\": " << best << ", \"x_m\": " << json_number(p.location[0])
      << ", \"y_m\": " << json_number(p.location[1]) << ", \"time_s\": " << json_number(when)
      << ", \"why\": " << json_string(why) << ", \"risk\": " << json_number(coupled.risk(best))
      << ", \"pore_fraction\": " << json_number(p.output.pore_fraction)
      << ", \"status\": " << json_string(p.status) << "}";
    return j.str();
  }

  template <int dim>
  std::string
  CouplingOutput<dim>::critical_point_flat() const
  {
    // The same as top-level keys, for tools that do not walk objects.
    const std::string j = critical_point_json();
    if (j == "null")
      return ",\n  \"critical_point_id\": null";
    const auto value = [&](const std::string &key)
    {
      const auto from = j.find("\"" + key + "\": ") + key.size() + 4;
      std::size_t to  = from;
      if (j[from] == '"')
        to = j.find('"', from + 1) + 1;
      else
        to = j.find_first_of(",}", from);
      return j.substr(from, to - from);
    };
    return ",\n  \"critical_point_id\": " + value("point") +
           ",\n  \"critical_point_time_s\": " + value("time_s") +
           ",\n  \"critical_point_status\": " + value("status");
  }

  template <int dim>
  std::string
  CouplingOutput<dim>::critical_point_text() const
  {
    return critical_point_json();
  }

  template <int dim>
  void
  CouplingOutput<dim>::write_summary(const double end_time, const double wall_seconds) const
  {
    if (!root)
      return;
    const auto &points = coupled.points();
    unsigned int n_failed = 0, n_torn = 0;
    // A point that tore counts as torn to the end, whatever it answers later.
    for (unsigned int i = 0; i < points.size(); ++i)
    {
      n_failed += points[i].failed;
      n_torn += i < coupled.risk_histories().size() && coupled.risk_histories()[i].torn_time >= 0.;
    }
    const auto &c = coupled;
    micro::AtomicFile summary(file("summary.json"));
    summary.stream() << "{\n  \"mode\": " << json_string(c.get_parameters().mode)
                     << ",\n  \"rve\": " << json_string(c.get_parameters().rve)
                     << ",\n  \"selection\": " << json_string(c.get_parameters().selection)
                     << ",\n  \"end_time_s\": " << json_number(end_time)
                     << ",\n  \"n_points\": " << points.size()
                     << ",\n  \"n_macro_steps\": " << c.n_macro_steps
                     << ",\n  \"n_rve_steps\": " << c.n_rve_steps()
                     << ",\n  \"n_cuts\": " << c.n_cuts
                     << ",\n  \"n_failed_points\": " << n_failed
                     << ",\n  \"n_torn_points\": " << n_torn
                     << ",\n  \"n_events\": " << c.events().size()
                     << ",\n  \"n_reused_solves\": " << c.n_reused
                     << ",\n  \"two_way_solves\": " << c.n_two_way_solves
                     << ",\n  \"most_two_way_iterations\": " << c.most_two_way_iterations
                     << ",\n  \"two_way_law_uses\": " << (c.laws() ? c.laws()->n_law_uses : 0)
                     << ",\n  \"two_way_permeability_uses\": "
                     << (c.laws() ? c.laws()->n_permeability_uses : 0)
                     << ",\n  \"rve_wall_s\": " << json_number(c.rve_wall_time())
                     << ",\n  \"wall_s\": " << json_number(wall_seconds)
                     << ",\n  \"n_output_steps\": " << risk_files.size()
                     << ",\n  \"critical_point\": " << critical_point_json()
                     << critical_point_flat() << "\n}\n";
    summary.commit();
  }

  template <int dim>
  void
  CouplingOutput<dim>::save(std::ostream &out) const
  {
    const auto put_string = [&](const std::string &s)
    {
      const std::uint64_t n = s.size();
      out.write(reinterpret_cast<const char *>(&n), sizeof(n));
      out.write(s.data(), n);
    };
    const std::uint64_t n_rows = rows.size(), n_files = risk_files.size();
    out.write(reinterpret_cast<const char *>(&n_rows), sizeof(n_rows));
    for (const auto &r : rows)
      put_string(r);
    out.write(reinterpret_cast<const char *>(&n_files), sizeof(n_files));
    for (const auto &[t, f] : risk_files)
    {
      out.write(reinterpret_cast<const char *>(&t), sizeof(t));
      put_string(f);
    }
  }

  template <int dim>
  void
  CouplingOutput<dim>::load(std::istream &in)
  {
    const auto get_size = [&]()
    {
      std::uint64_t n = 0;
      in.read(reinterpret_cast<char *>(&n), sizeof(n));
      if (!in || n > (1ull << 30))
        throw macro::SolverError("coupling output state: a corrupt count");
      return n;
    };
    const auto get_string = [&]()
    {
      std::string s(get_size(), '\0');
      in.read(s.data(), s.size());
      return s;
    };
    rows.resize(get_size());
    for (auto &r : rows)
      r = get_string();
    risk_files.resize(get_size());
    for (auto &[t, f] : risk_files)
    {
      in.read(reinterpret_cast<char *>(&t), sizeof(t));
      f = get_string();
      // The resumed run still owns the earlier files (they are its result).
      file(f);
    }
    if (!in)
      throw macro::SolverError("coupling output state: the file is truncated");
  }

  template class CouplingOutput<2>;
  template class CouplingOutput<3>;
} // namespace hottear::coupling
