#include <micro/output/atomic_file.h>
#include <micro/output/step_pictures.h>
#include <micro/output/svg_style.h>

#include <algorithm>
#include <array>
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

    /** Displacement of grain b across channel @p c (a periodic image also moves with the mean
     * gradient). */
    Point
    shift_of_b(const StepView &view, const unsigned c)
    {
      const Channel &ch = view.topology.channels[c];
      return view.state.displacement[ch.grains[1]] + view.state.displacement_gradient * ch.offset;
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

    /**
     * One step picture being drawn: the pixel frame, the scales, and one
     * function per layer, bottom to top.
     */
    class StepSvg
    {
    public:
      StepSvg(const StepView &view, const StepPictureOptions &options, std::ostream &out);

      void
      draw_liquid();
      void
      draw_solids();
      void
      draw_pores();
      void
      draw_initial();
      void
      draw_forces();
      void
      draw_flow();
      void
      draw_velocities();
      void
      draw_legend();

      double width = 0, height = 0;

    private:
      double
      X(const double x) const
      {
        return pad + (x - x_lo) * scale;
      }
      double
      Y(const double y) const
      {
        return pad + (y_hi - y) * scale;
      }
      std::string
      points(const std::vector<Point> &polygon) const;
      std::string
      line(const Point &a, const Point &b) const;
      /** An arrow from @p from (pixels) by @p d (pixels). */
      void
      arrow(const Point &from, const Point &d, const char *css);
      double
      flow_px(const double q) const
      {
        return q_scale > 0 ? options.max_line_px * std::abs(q) / q_scale : 0.;
      }
      double
      force_px(const double f) const
      {
        return f_scale > 0 ? options.max_line_px * f / f_scale : 0.;
      }
      std::string
      fill(unsigned grain) const;
      /** A legend label at (@p x, @p y); returns where the next item starts. */
      double
      label(double x, double y, const std::string &text);

      const StepView &view;
      const Topology &topology;
      const StepPictureOptions &options;
      std::ostream &out;
      const Clusters clusters;
      /** Every grain's solid at its displaced position. */
      std::vector<std::vector<Point>> solids;
      /** Scales: the given ones, or this step's largest values. */
      double v_scale = 0, q_scale = 0, f_scale = 0;
      /** Pixels per metre, nucleus spacing, arrow at v_scale, solid edges, pores (pixels). */
      double scale = 0, spacing_px = 0, arrow_px = 0, edge_px = 0, pore_px = 0;
      /** The drawn region (m) and the padding around it (pixels). */
      double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
      const double pad = 10, legend_height = 92;
    };

    StepSvg::StepSvg(const StepView &view, const StepPictureOptions &options, std::ostream &out)
        : view(view), topology(view.topology), options(options), out(out),
          clusters(find_clusters(view.topology, view.state)), solids(view.topology.n_grains())
    {
      const Box &box = topology.box;
      double v_max = 0, q_max = 0, f_max = 0;
      for (const Point &v : view.solution.grain_velocity)
        v_max = std::max(v_max, v.norm());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!view.state.bridged[c])
        {
          q_max = std::max(q_max, std::abs(channel_flow(view, c)));
          f_max = std::max(f_max, channel_force(view, c).force.norm());
        }
      v_scale = options.velocity_scale > 0 ? options.velocity_scale : v_max;
      q_scale = options.flux_scale > 0 ? options.flux_scale : q_max;
      f_scale = options.force_scale > 0 ? options.force_scale : f_max;

      scale                = options.width_px / box.width;
      const double spacing = std::sqrt(box.area() / std::max(1u, topology.n_grains()));
      spacing_px           = scale * spacing;
      arrow_px             = 0.8 * spacing_px;
      edge_px              = std::max(0.3, std::min(0.8, 0.08 * spacing_px));
      pore_px              = std::max(3.0, 0.06 * spacing_px);

      // The initial RVE with a margin, grown to whatever moved further
      // (solids and velocity arrows).
      const double margin = options.margin_fraction * box.width;
      x_lo = -margin, x_hi = box.width + margin, y_lo = -margin, y_hi = box.height + margin;
      const auto include = [&](const Point &p)
      {
        x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x());
        y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
      };
      for (unsigned g = 0; g < topology.n_grains(); ++g)
      {
        solids[g] = solid_polygon(topology, view.solid, g);
        for (Point &p : solids[g])
          include(p += view.state.displacement[g]);
        if (options.draw_velocity && v_scale > 0)
          include(topology.grains[g].nucleus + view.state.displacement[g] +
                  view.solution.grain_velocity[g] * (0.8 * spacing / v_scale));
      }
      width  = (x_hi - x_lo) * scale + 2 * pad;
      height = (y_hi - y_lo) * scale + 2 * pad + legend_height;
    }

    std::string
    StepSvg::points(const std::vector<Point> &polygon) const
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2);
      for (const Point &p : polygon)
        s << X(p.x()) << "," << Y(p.y()) << " ";
      return s.str();
    }

    std::string
    StepSvg::line(const Point &a, const Point &b) const
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << "x1=\"" << X(a.x()) << "\" y1=\"" << Y(a.y())
        << "\" x2=\"" << X(b.x()) << "\" y2=\"" << Y(b.y()) << "\"";
      return s.str();
    }

    std::string
    StepSvg::fill(const unsigned grain) const
    {
      const unsigned k = clusters.cluster_of[grain];
      return clusters.size[k] < 2 ? svg_style::single_grain_fill()
                                  : svg_style::cluster_fill(clusters.first_grain[k]);
    }

    void
    StepSvg::draw_liquid()
    {
      const NetworkState &state = view.state;
      out << "<g fill=\"" << liquid_fill << "\" stroke=\"none\">\n";
      // Every cell at its grain's displacement ...
      for (unsigned g = 0; g < topology.n_grains(); ++g)
      {
        std::vector<Point> cell = topology.grains[g].corners;
        for (Point &p : cell)
          p += state.displacement[g];
        out << "<polygon points=\"" << points(cell) << "\"/>\n";
      }
      // ... the pockets at the junctions, between the corners that meet
      // there, each moved with its own grain (periodic corners lie in
      // different images; the cells cover those well enough) ...
      if (topology.boundary == BoundaryKind::box)
      {
        std::vector<std::vector<Point>> pocket(topology.n_vertices());
        for (unsigned g = 0; g < topology.n_grains(); ++g)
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
      // ... and every film along its whole edge between its two displaced
      // faces (the solids cover what lies under them), so the strip that
      // opens between two cells is liquid to its ends.
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!state.bridged[c] && !is_pore(view, c))
        {
          const Channel &ch = topology.channels[c];
          const double h0   = half_width(ch.height, view.solid.channel_solid_fraction[c]);
          const Point ua = state.displacement[ch.grains[0]], ub = shift_of_b(view, c);
          const Point i = ch.end_points[0], j = ch.end_points[1];
          out << "<polygon points=\""
              << points({ i - h0 * ch.normal + ua,
                          j - h0 * ch.normal + ua,
                          j + h0 * ch.normal + ub,
                          i + h0 * ch.normal + ub })
              << "\"/>\n";
        }
      out << "</g>\n";
    }

    void
    StepSvg::draw_solids()
    {
      out << "<g stroke=\"" << solid_edge << "\" stroke-width=\"" << edge_px << "\">\n";
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        out << "<polygon points=\"" << points(solids[g]) << "\" fill=\"" << fill(g) << "\"/>\n";
      out << "</g>\n";
      // Bridges: the closed film in its cluster's colour.
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (view.state.bridged[c])
        {
          const auto ends = channel_centre_line(view, c);
          out << "<line " << line(ends[0], ends[1]) << " stroke=\""
              << fill(topology.channels[c].grains[0]) << "\" stroke-width=\"" << 4 * edge_px
              << "\"/>\n";
        }
    }

    void
    StepSvg::draw_pores()
    {
      // The film drawn empty, wide enough to be seen at any film width.
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (is_pore(view, c))
        {
          const auto ends = channel_centre_line(view, c);
          const double w  = std::max(pore_px, 2 * view.solution.channel_half_width[c] * scale);
          out << "<g class=\"pore\"><line " << line(ends[0], ends[1]) << " stroke=\""
              << pore_rim_colour << "\" stroke-width=\"" << w + 1.5 << "\"/><line "
              << line(ends[0], ends[1]) << " stroke=\"white\" stroke-width=\"" << w << "\"/></g>\n";
        }
    }

    void
    StepSvg::draw_initial()
    {
      if (options.draw_initial_grains)
      {
        out << "<g class=\"initial-grains\" fill=\"none\" stroke=\"rgb(90,90,90)\" stroke-width=\""
            << 0.6 * edge_px << "\" stroke-dasharray=\"3,2\">\n";
        for (unsigned g = 0; g < topology.n_grains(); ++g)
          out << "<polygon points=\"" << points(solid_polygon(topology, view.solid, g)) << "\"/>\n";
        out << "</g>\n";
      }
      const Box &box = topology.box;
      out << "<rect class=\"initial\" x=\"" << X(0) << "\" y=\"" << Y(box.height) << "\" width=\""
          << box.width * scale << "\" height=\"" << box.height * scale
          << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1.2\" stroke-dasharray=\"8,5\"/>\n";
    }

    void
    StepSvg::draw_forces()
    {
      if (!options.draw_forces)
        return;
      // Between the nuclei of every pair of grains with a film.
      out << "<g stroke-linecap=\"round\" opacity=\"0.85\">\n";
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!view.state.bridged[c])
        {
          const Channel &ch    = topology.channels[c];
          const ChannelForce f = channel_force(view, c);
          const Point a =
              topology.grains[ch.grains[0]].nucleus + view.state.displacement[ch.grains[0]];
          const Point b = topology.grains[ch.grains[1]].nucleus + ch.offset + shift_of_b(view, c);
          const bool traction = f.normal > 0;
          out << "<line class=\"force " << (traction ? "traction" : "compression") << "\" "
              << line(a, b) << " stroke=\"" << (traction ? traction_colour : compress_colour)
              << "\" stroke-width=\"" << std::setprecision(4) << force_px(f.force.norm())
              << std::setprecision(2) << "\"/>\n";
        }
      out << "</g>\n";
    }

    void
    StepSvg::draw_flow()
    {
      if (!options.draw_flow)
        return;
      // Along every liquid channel, a triangle in its direction where the line is wide enough.
      out << "<g stroke=\"" << flow_colour << "\" fill=\"" << flow_colour
          << "\" stroke-linecap=\"butt\">\n";
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (!view.state.bridged[c] && !is_pore(view, c))
        {
          const double q  = channel_flow(view, c);
          const double w  = flow_px(q);
          const auto ends = channel_centre_line(view, c);
          out << "<line class=\"flow\" " << line(ends[0], ends[1]) << " stroke-width=\""
              << std::setprecision(4) << w << std::setprecision(2) << "\"/>\n";
          if (w < 0.2 * options.max_line_px)
            continue;
          // Pixel frame (y down): the tip points from i to j for q > 0.
          const Point pi(X(ends[0].x()), Y(ends[0].y())), pj(X(ends[1].x()), Y(ends[1].y()));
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

    void
    StepSvg::arrow(const Point &from, const Point &d, const char *css)
    {
      const double length = d.norm();
      if (length < 0.5)
        return;
      const Point t     = d / length, n(-t.y(), t.x());
      const double head = std::min(0.4 * length, 2.5 + 0.08 * arrow_px);
      const Point tip = from + d, base = tip - head * t;
      out << "<g class=\"" << css << "\"><line x1=\"" << from.x() << "\" y1=\"" << from.y()
          << "\" x2=\"" << base.x() << "\" y2=\"" << base.y() << "\" stroke=\"" << velocity_colour
          << "\" stroke-width=\"1\"/><polygon fill=\"" << velocity_colour << "\" points=\""
          << tip.x() << "," << tip.y() << " " << (base + 0.45 * head * n).x() << ","
          << (base + 0.45 * head * n).y() << " " << (base - 0.45 * head * n).x() << ","
          << (base - 0.45 * head * n).y() << "\"/></g>\n";
    }

    void
    StepSvg::draw_velocities()
    {
      if (!options.draw_velocity || !(v_scale > 0))
        return;
      // Arrows from the displaced nuclei (pixel y points down).
      for (unsigned g = 0; g < topology.n_grains(); ++g)
      {
        const Point p = topology.grains[g].nucleus + view.state.displacement[g];
        const Point v = view.solution.grain_velocity[g] * (arrow_px / v_scale);
        arrow(Point(X(p.x()), Y(p.y())), Point(v.x(), -v.y()), "velocity");
      }
    }

    double
    StepSvg::label(const double x, const double y, const std::string &text)
    {
      out << "<text x=\"" << x << "\" y=\"" << y + 4 << "\" font-size=\"12\">" << text
          << "</text>\n";
      return x + 7.2 * static_cast<double>(text.size()) + 18;
    }

    void
    StepSvg::draw_legend()
    {
      // A caption, then a row of length, velocity, outline and pore symbols,
      // then a row of line widths.
      unsigned n_pores = 0, largest = 0;
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        n_pores += is_pore(view, c) ? 1 : 0;
      for (const unsigned s : clusters.size)
        largest = std::max(largest, s);
      const double top = height - legend_height;
      const double y1 = top + 18, y2 = top + 48, y3 = top + 76;
      out << std::defaultfloat << std::setprecision(4);
      out << "<text x=\"" << pad << "\" y=\"" << y1 << "\" font-size=\"13\">" << options.caption
          << (options.caption.empty() ? "" : ". ") << topology.n_grains() << " grains, "
          << clusters.n_clusters() << " clusters (largest " << largest << "), " << n_pores
          << " pores</text>\n";

      double x         = pad;
      const double bar = svg_style::nice_length(topology.box.width);
      out << "<line class=\"legend\" x1=\"" << x << "\" y1=\"" << y2 << "\" x2=\""
          << x + bar * scale << "\" y2=\"" << y2 << "\" stroke=\"black\" stroke-width=\"3\"/>\n";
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
      label(x + 32, y2, "pore");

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
              << "\" y2=\"" << y3 << "\" stroke=\""
              << (traction ? traction_colour : compress_colour) << "\" stroke-width=\""
              << force_px(f_ref) << "\"/>\n";
          x = label(x + 46,
                    y3,
                    std::string(traction ? "traction " : "compression ") + short_number(f_ref) +
                        " N/m");
        }
      }
    }
  } // namespace

  void
  check_step_view(const StepView &view)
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
      throw std::invalid_argument("step pictures: the state, solution or pore flags do not match "
                                  "the topology (one value per grain, channel or vertex expected)");
  }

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

  std::array<Point, 2>
  channel_centre_line(const StepView &view, const unsigned channel)
  {
    const Channel &ch  = view.topology.channels[channel];
    const Point middle = 0.5 * (view.state.displacement[ch.grains[0]] + shift_of_b(view, channel));
    return { { ch.end_points[0] + middle, ch.end_points[1] + middle } };
  }

  void
  write_step_svg(const StepView &view,
                 const std::string &file_name,
                 const StepPictureOptions &options)
  {
    check_step_view(view);
    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::fixed << std::setprecision(2);
    StepSvg svg(view, options, out);
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << svg.width << "\" height=\""
        << svg.height << "\" viewBox=\"0 0 " << svg.width << " " << svg.height
        << "\" font-family=\"sans-serif\">\n";
    out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    svg.draw_liquid();
    svg.draw_solids();
    svg.draw_pores();
    svg.draw_initial();
    svg.draw_forces();
    svg.draw_flow();
    svg.draw_velocities();
    svg.draw_legend();
    out << "</svg>\n";
    file.commit();
  }
} // namespace hottear::micro
