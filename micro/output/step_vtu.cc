#include <micro/output/atomic_file.h>
#include <micro/output/step_vtu.h>

#include <iomanip>

namespace hottear::micro
{
  namespace
  {
    /** Writes the VTU head, Points and Cells of polygons/lines given as point lists. */
    void
    write_cells(std::ostream &out,
                const std::vector<std::vector<Point>> &cells,
                const unsigned vtk_type)
    {
      std::size_t n_points = 0;
      for (const auto &cell : cells)
        n_points += cell.size();
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\""
          << cells.size()
          << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
             "format=\"ascii\">\n";
      for (const auto &cell : cells)
        for (const Point &p : cell)
          out << p.x() << " " << p.y() << " 0\n";
      out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
             "format=\"ascii\">\n";
      std::size_t next = 0;
      for (const auto &cell : cells)
      {
        for (std::size_t k = 0; k < cell.size(); ++k)
          out << next++ << " ";
        out << "\n";
      }
      out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      next = 0;
      for (const auto &cell : cells)
        out << (next += cell.size()) << "\n";
      out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < cells.size(); ++k)
        out << vtk_type << "\n";
      out << "</DataArray>\n</Cells>\n";
    }

    /** One scalar (Float64) array of @p n values. */
    template <typename F>
    void
    scalar_array(std::ostream &out, const char *name, const std::size_t n, const F &value)
    {
      out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < n; ++k)
        out << value(k) << "\n";
      out << "</DataArray>\n";
    }

    /** One 3-component (x, y, 0) array of @p n vectors. */
    template <typename F>
    void
    vector_array(std::ostream &out, const char *name, const std::size_t n, const F &value)
    {
      out << "<DataArray type=\"Float64\" Name=\"" << name
          << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < n; ++k)
      {
        const Point p = value(k);
        out << p.x() << " " << p.y() << " 0\n";
      }
      out << "</DataArray>\n";
    }
  } // namespace

  void
  write_step_grains_vtu(const StepView &view, const std::string &file_name)
  {
    check_step_view(view);
    const Topology &topology = view.topology;
    const unsigned n         = topology.n_grains();
    std::vector<std::vector<Point>> cells(n);
    for (unsigned g = 0; g < n; ++g)
    {
      cells[g] = solid_polygon(topology, view.solid, g);
      for (Point &p : cells[g])
        p += view.state.displacement[g];
    }
    const Clusters clusters = find_clusters(topology, view.state);
    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::setprecision(12);
    write_cells(out, cells, 7); // VTK_POLYGON
    out << "<CellData>\n";
    scalar_array(out, "grain_id", n, [](std::size_t g) { return double(g); });
    scalar_array(
        out, "cluster_id", n, [&](std::size_t g) { return double(clusters.cluster_of[g]); });
    scalar_array(out,
                 "cluster_size",
                 n,
                 [&](std::size_t g) { return double(clusters.size[clusters.cluster_of[g]]); });
    scalar_array(
        out, "orientation_rad", n, [&](std::size_t g) { return topology.grains[g].orientation; });
    vector_array(
        out, "velocity_m_per_s", n, [&](std::size_t g) { return view.solution.grain_velocity[g]; });
    vector_array(
        out, "displacement_m", n, [&](std::size_t g) { return view.state.displacement[g]; });
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    file.commit();
  }

  void
  write_step_channels_vtu(const StepView &view, const std::string &file_name)
  {
    check_step_view(view);
    const Topology &topology = view.topology;
    const unsigned n         = topology.n_channels();
    std::vector<std::vector<Point>> cells(n);
    for (unsigned c = 0; c < n; ++c)
    {
      const auto line = channel_centre_line(view, c);
      cells[c]        = { line[0], line[1] };
    }
    const auto &p       = view.solution.vertex_pressure;
    const auto pressure = [&](std::size_t c)
    {
      const Channel &ch = topology.channels[c];
      return 0.5 * (p[ch.vertices[0]] + p[ch.vertices[1]]);
    };
    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::setprecision(12);
    write_cells(out, cells, 3); // VTK_LINE
    out << "<PointData>\n";
    scalar_array(out,
                 "pressure_Pa",
                 2 * std::size_t(n),
                 [&](std::size_t k) { return p[topology.channels[k / 2].vertices[k % 2]]; });
    out << "</PointData>\n<CellData>\n";
    scalar_array(out, "channel_id", n, [](std::size_t c) { return double(c); });
    scalar_array(
        out, "grain_a", n, [&](std::size_t c) { return double(topology.channels[c].grains[0]); });
    scalar_array(
        out, "grain_b", n, [&](std::size_t c) { return double(topology.channels[c].grains[1]); });
    scalar_array(out, "flux_m2_per_s", n, [&](std::size_t c) { return channel_flow(view, c); });
    vector_array(out,
                 "flow_m2_per_s",
                 n,
                 [&](std::size_t c)
                 { return Point(channel_flow(view, c) * topology.channels[c].tangent); });
    vector_array(
        out, "force_N_per_m", n, [&](std::size_t c) { return channel_force(view, c).force; });
    scalar_array(out,
                 "normal_force_N_per_m",
                 n,
                 [&](std::size_t c) { return channel_force(view, c).normal; });
    scalar_array(
        out, "half_width_m", n, [&](std::size_t c) { return view.solution.channel_half_width[c]; });
    scalar_array(out, "pressure_Pa", n, pressure);
    scalar_array(out,
                 "pore",
                 n,
                 [&](std::size_t c) { return !view.pore.empty() && view.pore[c] ? 1. : 0.; });
    scalar_array(out, "bridged", n, [&](std::size_t c) { return view.state.bridged[c] ? 1. : 0.; });
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    file.commit();
  }

  void
  PvdSeries::add(const double time, const std::vector<std::string> &parts)
  {
    steps.emplace_back(time, parts);
  }

  void
  PvdSeries::write(const std::string &file_name) const
  {
    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::setprecision(12);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n"
        << "<Collection>\n";
    for (const auto &[time, parts] : steps)
      for (std::size_t k = 0; k < parts.size(); ++k)
        out << "<DataSet timestep=\"" << time << "\" group=\"\" part=\"" << k << "\" file=\""
            << parts[k] << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
    file.commit();
  }
} // namespace hottear::micro
