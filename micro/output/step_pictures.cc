#include <micro/output/atomic_file.h>
#include <micro/output/step_pictures.h>
#include <micro/output/svg_style.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace hottear::micro
{
  namespace
  {
    /** Colours of the step pictures (forces red/blue as spec section 7 asks). */
    constexpr const char *liquid_fill     = "rgb(170,210,245)";
    constexpr const char *flow_colour     = "rgb(0,128,128)";
    constexpr const char *traction_colour = "rgb(215,25,28)";
    constexpr const char *compress_colour = "rgb(30,70,215)";
    constexpr const char *velocity_colour = "rgb(0,0,0)";
    constexpr const char *pore_rim_colour = "rgb(60,60,60)";
    constexpr const char *solid_edge      = "rgb(40,40,40)";

    bool
    is_pore(const StepView &view, const unsigned c)
    {
      return !view.pore.empty() && view.pore[c];
    }

    /** Displacement of grain b as seen across channel @p c (its periodic image moves with the mean
     * gradient). */
    Point
    shift_of_b(const StepView &view, const unsigned c)
    {
      const Channel &ch = view.topology.channels[c];
      return view.state.displacement[ch.grains[1]] + view.state.displacement_gradient * ch.offset;
    }

    /** The displaced centre line of channel @p c, from vertex i to j (grain a's frame). */
    std::array<Point, 2>
    centre_line(const StepView &view, const unsigned c)
    {
      const Channel &ch  = view.topology.channels[c];
      const Point middle = 0.5 * (view.state.displacement[ch.grains[0]] + shift_of_b(view, c));
      return { { ch.end_points[0] + middle, ch.end_points[1] + middle } };
    }

    /** A number with @p digits significant digits and no trailing noise. */
    std::string
    short_number(const double value, const int digits = 3)
    {
      std::ostringstream s;
      s.precision(digits);
      s << value;
      return s.str();
    }

    void
    check_sizes(const StepView &view)
    {
      const Topology &t = view.topology;
      if (view.state.displacement.size() != t.n_grains() ||
          view.state.bridged.size() != t.n_channels() ||
          view.solution.grain_velocity.size() != t.n_grains() ||
          view.solution.channel_flux.size() != t.n_channels() ||
          view.solution.channel_force.size() != t.n_channels() ||
          view.solution.channel_half_width.size() != t.n_channels() ||
          view.solution.vertex_pressure.size() != t.n_vertices() ||
          (!view.pore.empty() && view.pore.size() != t.n_channels()))
        throw std::invalid_argument(
            "step pictures: the state, solution or pore flags do not match the "
            "topology (one value per grain, channel or vertex expected)");
    }
  } // namespace

  ChannelForce
  channel_force(const StepView &view, const unsigned channel)
  {
    const auto &f = view.solution.channel_force[channel];
    ChannelForce result;
    result.force  = 0.5 * (f[0] - f[1]);
    result.normal = -result.force.dot(view.topology.channels[channel].normal);
    return result;
  }

  double
  channel_flow(const StepView &view, const unsigned channel)
  {
    if (view.state.bridged[channel] || is_pore(view, channel))
      return 0;
    const auto &q = view.solution.channel_flux[channel];
    return 0.5 * (q[0] - q[1]);
  }

  void
  write_step_svg(const StepView &view,
                 const std::string &file_name,
                 const StepPictureOptions &options)
  {
    check_sizes(view);
    const Topology &topology        = view.topology;
    const NetworkState &state       = view.state;
    const NetworkSolution &solution = view.solution;
    const Box &box                  = topology.box;
    const unsigned n_grains         = topology.n_grains();
    const unsigned n_channels       = topology.n_channels();

    // Scales: the given ones, or this step's largest values.
    double v_max = 0, q_max = 0, f_max = 0;
    for (unsigned g = 0; g < n_grains; ++g)
      v_max = std::max(v_max, solution.grain_velocity[g].norm());
    for (unsigned c = 0; c < n_channels; ++c)
      if (!state.bridged[c])
      {
        q_max = std::max(q_max, std::abs(channel_flow(view, c)));
        f_max = std::max(f_max, channel_force(view, c).force.norm());
      }
    const double v_scale    = options.velocity_scale > 0 ? options.velocity_scale : v_max;
    const double q_scale    = options.flux_scale > 0 ? options.flux_scale : q_max;
    const double f_scale    = options.force_scale > 0 ? options.force_scale : f_max;
    const double scale      = options.width_px / box.width;
    const double spacing    = std::sqrt(box.area() / std::max(1u, n_grains));
    const double spacing_px = scale * spacing;
    const double arrow_px   = 0.8 * spacing_px; // at v_scale
    const double edge_px    = std::max(0.3, std::min(0.8, 0.08 * spacing_px));
    const auto flow_px      = [&](const double q)
    { return q_scale > 0 ? options.max_line_px * std::abs(q) / q_scale : 0.; };
    const auto force_px = [&](const double f)
    { return f_scale > 0 ? options.max_line_px * f / f_scale : 0.; };

    // The view: the initial RVE with a margin, grown to whatever moved
    // further (solids and velocity arrows).
    std::vector<std::vector<Point>> solids(n_grains);
    double x_lo        = -options.margin_fraction * box.width,
           x_hi        = box.width * (1 + options.margin_fraction);
    double y_lo        = -options.margin_fraction * box.width,
           y_hi        = box.height + options.margin_fraction * box.width;
    const auto include = [&](const Point &p)
    {
      x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x());
      y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
    };
    for (unsigned g = 0; g < n_grains; ++g)
    {
      solids[g] = solid_polygon(topology, view.solid, g);
      for (Point &p : solids[g])
        include(p += state.displacement[g]);
      if (options.draw_velocity && v_scale > 0)
        include(topology.grains[g].nucleus + state.displacement[g] +
                solution.grain_velocity[g] * (0.8 * spacing / v_scale));
    }
    const double pad     = 10;
    const double width   = (x_hi - x_lo) * scale + 2 * pad;
    const double picture = (y_hi - y_lo) * scale + 2 * pad;
    const double legend  = 92;
    const double height  = picture + legend;
    const auto X         = [&](const double x) { return pad + (x - x_lo) * scale; };
    const auto Y         = [&](const double y) { return pad + (y_hi - y) * scale; };
    const auto xy        = [&](const Point &p)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << X(p.x()) << "," << Y(p.y());
      return s.str();
    };
    const auto points = [&](const std::vector<Point> &polygon)
    {
      std::string s;
      for (const Point &p : polygon)
        s += xy(p) + " ";
      return s;
    };
    const auto line_attributes = [&](const Point &a, const Point &b)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << "x1=\"" << X(a.x()) << "\" y1=\"" << Y(a.y())
        << "\" x2=\"" << X(b.x()) << "\" y2=\"" << Y(b.y()) << "\"";
      return s.str();
    };

    const Clusters clusters = find_clusters(topology, state);
    const auto fill         = [&](const unsigned g) -> std::string
    {
      const unsigned k = clusters.cluster_of[g];
      return clusters.size[k] < 2 ? svg_style::single_grain_fill()
                                  : svg_style::cluster_fill(clusters.first_grain[k]);
    };
    unsigned n_pores = 0, largest = 0;
    for (unsigned c = 0; c < n_channels; ++c)
      n_pores += is_pore(view, c) ? 1 : 0;
    for (const unsigned s : clusters.size)
      largest = std::max(largest, s);

    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::fixed << std::setprecision(2);
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\">\n";
    out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

    // Liquid: every cell at its grain's displacement, and every open film
    // between its two displaced faces (the cells alone leave a gap where a
    // film opened).
    out << "<g fill=\"" << liquid_fill << "\" stroke=\"none\">\n";
    for (unsigned g = 0; g < n_grains; ++g)
    {
      std::vector<Point> cell = topology.grains[g].corners;
      for (Point &p : cell)
        p += state.displacement[g];
      out << "<polygon points=\"" << points(cell) << "\"/>\n";
    }
    // The pockets at the junctions: the corners that meet there, each moved
    // with its own grain (cells moving apart leave a gap there). Periodic
    // corners lie in different images, and the cells cover them well enough.
    if (topology.boundary == BoundaryKind::box)
    {
      std::vector<std::vector<Point>> pocket(topology.n_vertices());
      for (unsigned g = 0; g < n_grains; ++g)
        for (std::size_t k = 0; k < topology.grains[g].vertices.size(); ++k)
          pocket[topology.grains[g].vertices[k]].push_back(topology.grains[g].corners[k] +
                                                           state.displacement[g]);
      for (auto &corners : pocket)
        if (corners.size() >= 3)
        {
          Point centre = Point::Zero();
          for (const Point &p : corners)
            centre += p / static_cast<double>(corners.size());
          std::sort(corners.begin(),
                    corners.end(),
                    [&](const Point &a, const Point &b)
                    {
                      return std::atan2(a.y() - centre.y(), a.x() - centre.x()) <
                             std::atan2(b.y() - centre.y(), b.x() - centre.x());
                    });
          out << "<polygon points=\"" << points(corners) << "\"/>\n";
        }
    }
    // The film along the whole edge (the solids cover what lies under
    // them), so the strip that opens between two cells is liquid to its ends.
    const auto film = [&](const unsigned c)
    {
      const Channel &ch = topology.channels[c];
      const double h0   = half_width(ch.height, view.solid.channel_solid_fraction[c]);
      const Point ua = state.displacement[ch.grains[0]], ub = shift_of_b(view, c);
      const Point i = ch.end_points[0], j = ch.end_points[1];
      return std::vector<Point>{ i - h0 * ch.normal + ua,
                                 j - h0 * ch.normal + ua,
                                 j + h0 * ch.normal + ub,
                                 i + h0 * ch.normal + ub };
    };
    for (unsigned c = 0; c < n_channels; ++c)
      if (!state.bridged[c] && !is_pore(view, c))
        out << "<polygon points=\"" << points(film(c)) << "\"/>\n";
    out << "</g>\n";

    // Solids, shaded by cluster; bridges in their cluster's colour.
    out << "<g stroke=\"" << solid_edge << "\" stroke-width=\"" << edge_px << "\">\n";
    for (unsigned g = 0; g < n_grains; ++g)
      out << "<polygon points=\"" << points(solids[g]) << "\" fill=\"" << fill(g) << "\"/>\n";
    out << "</g>\n";
    for (unsigned c = 0; c < n_channels; ++c)
      if (state.bridged[c])
      {
        const auto line = centre_line(view, c);
        out << "<line " << line_attributes(line[0], line[1]) << " stroke=\""
            << fill(topology.channels[c].grains[0]) << "\" stroke-width=\"" << 4 * edge_px
            << "\"/>\n";
      }

    // Pores: the film drawn empty, wide enough to be seen at any film width.
    const double pore_px = std::max(3.0, 0.06 * spacing_px);
    for (unsigned c = 0; c < n_channels; ++c)
      if (is_pore(view, c))
      {
        const auto line = centre_line(view, c);
        const double w  = std::max(pore_px, 2 * solution.channel_half_width[c] * scale);
        out << "<g class=\"pore\"><line " << line_attributes(line[0], line[1]) << " stroke=\""
            << pore_rim_colour << "\" stroke-width=\"" << w + 1.5 << "\"/><line "
            << line_attributes(line[0], line[1]) << " stroke=\"white\" stroke-width=\"" << w
            << "\"/></g>\n";
      }

    // The initial RVE (and optionally the initial solids), dashed.
    if (options.draw_initial_grains)
    {
      out << "<g class=\"initial-grains\" fill=\"none\" stroke=\"rgb(90,90,90)\" stroke-width=\""
          << 0.6 * edge_px << "\" stroke-dasharray=\"3,2\">\n";
      for (unsigned g = 0; g < n_grains; ++g)
        out << "<polygon points=\"" << points(solid_polygon(topology, view.solid, g)) << "\"/>\n";
      out << "</g>\n";
    }
    out << "<rect class=\"initial\" x=\"" << X(0) << "\" y=\"" << Y(box.height) << "\" width=\""
        << box.width * scale << "\" height=\"" << box.height * scale
        << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1.2\" stroke-dasharray=\"8,5\"/>\n";

    // Forces between the nuclei of every pair of grains with a film.
    if (options.draw_forces)
    {
      out << "<g stroke-linecap=\"round\" opacity=\"0.85\">\n";
      for (unsigned c = 0; c < n_channels; ++c)
        if (!state.bridged[c])
        {
          const Channel &ch    = topology.channels[c];
          const ChannelForce f = channel_force(view, c);
          const Point a = topology.grains[ch.grains[0]].nucleus + state.displacement[ch.grains[0]];
          const Point b = topology.grains[ch.grains[1]].nucleus + ch.offset + shift_of_b(view, c);
          const bool traction = f.normal > 0;
          out << "<line class=\"force " << (traction ? "traction" : "compression") << "\" "
              << line_attributes(a, b) << " stroke=\""
              << (traction ? traction_colour : compress_colour) << "\" stroke-width=\""
              << std::setprecision(4) << force_px(f.force.norm()) << std::setprecision(2)
              << "\"/>\n";
        }
      out << "</g>\n";
    }

    // Flow along every liquid channel, a triangle in its direction where it is visible.
    if (options.draw_flow)
    {
      out << "<g stroke=\"" << flow_colour << "\" fill=\"" << flow_colour
          << "\" stroke-linecap=\"butt\">\n";
      for (unsigned c = 0; c < n_channels; ++c)
        if (!state.bridged[c] && !is_pore(view, c))
        {
          const double q  = channel_flow(view, c);
          const double w  = flow_px(q);
          const auto line = centre_line(view, c);
          out << "<line class=\"flow\" " << line_attributes(line[0], line[1]) << " stroke-width=\""
              << std::setprecision(4) << w << std::setprecision(2) << "\"/>\n";
          if (w < 0.2 * options.max_line_px)
            continue;
          // Pixel frame (y down): the triangle's tip points from i to j for q > 0.
          const Point pi(X(line[0].x()), Y(line[0].y())), pj(X(line[1].x()), Y(line[1].y()));
          const double length = (pj - pi).norm();
          if (length < 1e-9)
            continue;
          const Point t = (q > 0 ? 1. : -1.) * (pj - pi) / length;
          const Point n(-t.y(), t.x());
          const double s  = std::min(0.45 * length, 2.2 + 1.6 * w);
          const Point m   = 0.5 * (pi + pj);
          const Point tip = m + 0.6 * s * t, back = m - 0.6 * s * t;
          out << "<polygon class=\"flow-dir\" stroke=\"none\" points=\"" << tip.x() << ","
              << tip.y() << " " << (back + 0.55 * s * n).x() << "," << (back + 0.55 * s * n).y()
              << " " << (back - 0.55 * s * n).x() << "," << (back - 0.55 * s * n).y() << "\"/>\n";
        }
      out << "</g>\n";
    }

    // Grain velocities: arrows from the displaced nuclei.
    const auto arrow = [&](const Point &from_px, const Point &d_px, const char *css)
    {
      const double length = d_px.norm();
      if (length < 0.5)
        return;
      const Point t     = d_px / length, n(-t.y(), t.x());
      const double head = std::min(0.4 * length, 2.5 + 0.08 * arrow_px);
      const Point tip = from_px + d_px, base = tip - head * t;
      out << "<g class=\"" << css << "\"><line x1=\"" << from_px.x() << "\" y1=\"" << from_px.y()
          << "\" x2=\"" << base.x() << "\" y2=\"" << base.y() << "\" stroke=\"" << velocity_colour
          << "\" stroke-width=\"1\"/><polygon fill=\"" << velocity_colour << "\" points=\""
          << tip.x() << "," << tip.y() << " " << (base + 0.45 * head * n).x() << ","
          << (base + 0.45 * head * n).y() << " " << (base - 0.45 * head * n).x() << ","
          << (base - 0.45 * head * n).y() << "\"/></g>\n";
    };
    if (options.draw_velocity && v_scale > 0)
      for (unsigned g = 0; g < n_grains; ++g)
      {
        const Point p = topology.grains[g].nucleus + state.displacement[g];
        const Point v = solution.grain_velocity[g] * (arrow_px / v_scale);
        arrow(Point(X(p.x()), Y(p.y())), Point(v.x(), -v.y()), "velocity");
      }

    // Legend: caption, then one row of scales.
    const double y1 = picture + 18, y2 = picture + 48, y3 = picture + 76;
    out << std::defaultfloat << std::setprecision(4);
    out << "<text x=\"" << pad << "\" y=\"" << y1 << "\" font-size=\"13\">" << options.caption
        << (options.caption.empty() ? "" : ". ") << n_grains << " grains, " << clusters.n_clusters()
        << " clusters (largest " << largest << "), " << n_pores << " pores</text>\n";
    double x         = pad;
    const auto label = [&](const double at, const double y, const std::string &text)
    {
      out << "<text x=\"" << at << "\" y=\"" << y + 4 << "\" font-size=\"12\">" << text
          << "</text>\n";
      return at + 7.2 * static_cast<double>(text.size()) + 18;
    };
    const double bar = svg_style::nice_length(box.width);
    out << "<line class=\"legend\" x1=\"" << x << "\" y1=\"" << y2 << "\" x2=\"" << x + bar * scale
        << "\" y2=\"" << y2 << "\" stroke=\"black\" stroke-width=\"3\"/>\n";
    x = label(x + bar * scale + 6, y2, short_number(bar * 1e6) + " µm");
    if (options.draw_velocity && v_scale > 0)
    {
      const double v_ref = svg_style::round_down(v_scale);
      arrow(Point(x, y2), Point(arrow_px * v_ref / v_scale, 0), "legend");
      x = label(x + arrow_px * v_ref / v_scale + 6,
                y2,
                "velocity " + short_number(v_ref * 1e6) + " µm/s");
    }
    out << "<rect class=\"legend\" x=\"" << x << "\" y=\"" << y2 - 7
        << "\" width=\"26\" height=\"14\" fill=\"none\""
        << " stroke=\"black\" stroke-width=\"1.2\" stroke-dasharray=\"8,5\"/>\n";
    x = label(x + 32, y2, "initial RVE");
    out << "<line class=\"legend\" x1=\"" << x << "\" y1=\"" << y2 << "\" x2=\"" << x + 26
        << "\" y2=\"" << y2 << "\" stroke=\"" << pore_rim_colour << "\" stroke-width=\""
        << pore_px + 1.5 << "\"/><line x1=\"" << x << "\" y1=\"" << y2 << "\" x2=\"" << x + 26
        << "\" y2=\"" << y2 << "\" stroke=\"white\" stroke-width=\"" << pore_px << "\"/>\n";
    x = label(x + 32, y2, "pore");

    x = pad;
    if (options.draw_flow && q_scale > 0)
    {
      const double q_ref = svg_style::round_down(q_scale);
      out << "<line class=\"legend\" x1=\"" << x << "\" y1=\"" << y3 << "\" x2=\"" << x + 40
          << "\" y2=\"" << y3 << "\" stroke=\"" << flow_colour << "\" stroke-width=\""
          << flow_px(q_ref) << "\"/>\n";
      x = label(x + 46, y3, "liquid flow " + short_number(q_ref) + " m²/s");
    }
    if (options.draw_forces && f_scale > 0)
    {
      const double f_ref = svg_style::round_down(f_scale);
      for (const bool traction : { true, false })
      {
        out << "<line class=\"legend\" x1=\"" << x << "\" y1=\"" << y3 << "\" x2=\"" << x + 40
            << "\" y2=\"" << y3 << "\" stroke=\"" << (traction ? traction_colour : compress_colour)
            << "\" stroke-width=\"" << force_px(f_ref) << "\"/>\n";
        x = label(x + 46,
                  y3,
                  std::string(traction ? "traction " : "compression ") + short_number(f_ref) +
                      " N/m");
      }
    }
    out << "</svg>\n";
    file.commit();
  }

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
    check_sizes(view);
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
    check_sizes(view);
    const Topology &topology = view.topology;
    const unsigned n         = topology.n_channels();
    std::vector<std::vector<Point>> cells(n);
    for (unsigned c = 0; c < n; ++c)
    {
      const auto line = centre_line(view, c);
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
    scalar_array(out, "pore", n, [&](std::size_t c) { return is_pore(view, c) ? 1. : 0.; });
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
