#include <micro/output/atomic_file.h>
#include <micro/output/rve_pictures.h>
#include <micro/output/svg_style.h>
#include <micro/tessellation/union_find.h>

#include <array>
#include <cmath>
#include <iomanip>

namespace hottear::micro
{
  namespace
  {
    using svg_style::nice_length;

    /** Fill colour of a grain from its orientation (a muted hue wheel over [0, pi/3)). */
    std::string
    grain_colour(const double orientation)
    {
      return svg_style::hue_colour(orientation / (M_PI / 3.));
    }
  } // namespace

  void
  write_svg(const Topology &topology,
            const SolidState &state,
            const std::string &file_name,
            const SvgOptions &options)
  {
    const Box &box      = topology.box;
    const double scale  = options.width_px / box.width;
    const double margin = 20, caption = 46;
    const double width  = options.width_px + 2 * margin;
    const double height = box.height * scale + 2 * margin + caption;
    const auto X        = [&](const double x) { return margin + x * scale; };
    const auto Y        = [&](const double y) { return margin + (box.height - y) * scale; };

    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::fixed << std::setprecision(2);
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" viewBox=\"0 0 " << width << " " << height << "\">\n";
    out << "<defs><clipPath id=\"box\"><rect x=\"" << X(0) << "\" y=\"" << Y(box.height)
        << "\" width=\"" << box.width * scale << "\" height=\"" << box.height * scale
        << "\"/></clipPath></defs>\n";
    out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    // Liquid everywhere, solid on top: the films are what remains visible.
    out << "<rect x=\"" << X(0) << "\" y=\"" << Y(box.height) << "\" width=\"" << box.width * scale
        << "\" height=\"" << box.height * scale << "\" fill=\"rgb(150,200,240)\"/>\n";

    const bool periodic       = topology.boundary == BoundaryKind::periodic;
    std::vector<Point> shifts = { Point(0, 0) };
    if (periodic)
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
          if (i != 0 || j != 0)
            shifts.emplace_back(i * box.width, j * box.height);

    const auto polygon_points = [&](const std::vector<Point> &polygon, const Point &shift)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2);
      for (const auto &p : polygon)
        s << X(p.x() + shift.x()) << "," << Y(p.y() + shift.y()) << " ";
      return s.str();
    };
    const double line =
        std::max(0.3, std::min(1.0, 0.15 * options.width_px / std::sqrt(topology.n_grains())));

    // Clusters of bridged grains, each with a colour of its own.
    const bool by_cluster = options.bridged.size() == topology.n_channels();
    std::vector<unsigned> cluster(topology.n_grains());
    std::vector<unsigned> cluster_size(topology.n_grains(), 0);
    if (by_cluster)
    {
      UnionFind sets(topology.n_grains());
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        if (options.bridged[c])
          sets.unite(topology.channels[c].grains[0], topology.channels[c].grains[1]);
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        ++cluster_size[cluster[g] = sets.find(g)];
    }
    const auto fill = [&](const unsigned g) -> std::string {
      if (!by_cluster)
        return grain_colour(topology.grains[g].orientation);
      if (cluster_size[cluster[g]] < 2)
        return svg_style::single_grain_fill();
      return svg_style::cluster_fill(cluster[g]);
    };
    unsigned n_clusters = 0, largest = 0;
    for (unsigned g = 0; g < topology.n_grains() && by_cluster; ++g)
      if (cluster_size[g] > 0)
      {
        ++n_clusters;
        largest = std::max(largest, cluster_size[g]);
      }

    out << "<g clip-path=\"url(#box)\">\n";
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto &grain = topology.grains[g];
      const auto solid  = solid_polygon(topology, state, g);
      for (const auto &shift : shifts)
      {
        if (options.draw_cells)
          out << "<polygon points=\"" << polygon_points(grain.corners, shift)
              << "\" fill=\"none\" stroke=\"rgb(60,90,130)\" stroke-width=\"" << 0.5 * line
              << "\" stroke-dasharray=\"2,2\"/>\n";
        out << "<polygon points=\"" << polygon_points(solid, shift) << "\" fill=\""
            << fill(g) << "\" stroke=\"rgb(40,40,40)\" stroke-width=\""
            << line << "\"/>\n";
      }
      if (options.label_grains)
        out << "<text x=\"" << X(grain.nucleus.x()) << "\" y=\"" << Y(grain.nucleus.y())
            << "\" font-size=\"9\" text-anchor=\"middle\" dominant-baseline=\"middle\""
            << " font-family=\"sans-serif\">" << g << "</text>\n";
    }
    // Bridges: the closed film filled with the cluster's solid.
    for (unsigned c = 0; c < topology.n_channels() && by_cluster; ++c)
      if (options.bridged[c])
      {
        const Channel &ch = topology.channels[c];
        for (const auto &shift : shifts)
          out << "<line x1=\"" << X(ch.end_points[0].x() + shift.x()) << "\" y1=\""
              << Y(ch.end_points[0].y() + shift.y()) << "\" x2=\"" << X(ch.end_points[1].x() + shift.x())
              << "\" y2=\"" << Y(ch.end_points[1].y() + shift.y()) << "\" stroke=\"" << fill(ch.grains[0])
              << "\" stroke-width=\"" << 4 * line << "\"/>\n";
      }
    out << "</g>\n";
    out << "<rect x=\"" << X(0) << "\" y=\"" << Y(box.height) << "\" width=\"" << box.width * scale
        << "\" height=\"" << box.height * scale
        << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";

    // Scale bar and caption.
    const double bar = nice_length(box.width);
    const double yb  = Y(0) + 18;
    out << "<line x1=\"" << X(0) << "\" y1=\"" << yb << "\" x2=\"" << X(bar) << "\" y2=\"" << yb
        << "\" stroke=\"black\" stroke-width=\"3\"/>\n";
    out << std::defaultfloat << std::setprecision(4);
    out << "<text x=\"" << X(bar) + 6 << "\" y=\"" << yb + 4
        << "\" font-size=\"12\" font-family=\"sans-serif\">" << bar * 1e6 << " µm</text>\n";
    out << "<text x=\"" << X(box.width) << "\" y=\"" << yb + 4
        << "\" font-size=\"12\" font-family=\"sans-serif\" text-anchor=\"end\">"
        << topology.n_grains() << " grains, " << (periodic ? "periodic" : "box")
        << ", g_s = " << solid_fraction(topology, state) << ", " << topology.n_channels() << " channels";
    if (by_cluster)
      out << ", " << n_clusters << " clusters (largest " << largest << ")";
    out << "</text>\n";
    out << "</svg>\n";
    file.commit();
  }

  void
  write_vtu(const Topology &topology, const SolidState &state, const std::string &file_name)
  {
    std::vector<std::vector<Point>> solids(topology.n_grains());
    std::size_t n_points = topology.n_vertices();
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      solids[g] = solid_polygon(topology, state, g);
      n_points += solids[g].size();
    }
    const std::size_t n_cells = topology.n_grains() + topology.n_channels();

    AtomicFile file(file_name);
    auto &out = file.stream();
    out << std::setprecision(12);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\""
        << n_cells << "\">\n";
    out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    // Vertices first (channel lines use them), then every grain's solid polygon.
    for (const auto &v : topology.vertices)
      out << v.position.x() << " " << v.position.y() << " 0\n";
    for (const auto &solid : solids)
      for (const auto &p : solid)
        out << p.x() << " " << p.y() << " 0\n";
    out << "</DataArray>\n</Points>\n<Cells>\n";
    out << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    std::size_t next = topology.n_vertices();
    for (const auto &solid : solids)
    {
      for (std::size_t k = 0; k < solid.size(); ++k)
        out << next + k << " ";
      out << "\n";
      next += solid.size();
    }
    for (const auto &c : topology.channels)
      out << c.vertices[0] << " " << c.vertices[1] << "\n";
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t offset = 0;
    for (const auto &solid : solids)
      out << (offset += solid.size()) << "\n";
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      out << (offset += 2) << "\n";
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (unsigned g = 0; g < topology.n_grains(); ++g)
      out << "7\n"; // VTK_POLYGON
    for (unsigned c = 0; c < topology.n_channels(); ++c)
      out << "3\n"; // VTK_LINE
    out << "</DataArray>\n</Cells>\n<CellData>\n";

    const auto array = [&](const char *name, const auto &grain_value, const auto &channel_value)
    {
      out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (unsigned g = 0; g < topology.n_grains(); ++g)
        out << grain_value(g) << "\n";
      for (unsigned c = 0; c < topology.n_channels(); ++c)
        out << channel_value(c) << "\n";
      out << "</DataArray>\n";
    };
    const auto minus_one = [](unsigned) { return -1.; };
    array(
        "grain_id", [](unsigned g) { return double(g); }, minus_one);
    array("channel_id", minus_one, [](unsigned c) { return double(c); });
    array(
        "orientation_rad", [&](unsigned g) { return topology.grains[g].orientation; }, minus_one);
    array(
        "solid_fraction",
        [&](unsigned g)
        {
          double solid = 0, total = 0;
          for (const auto &edge : topology.grains[g].edges)
          {
            const auto &t   = edge;
            const double gk = t.is_boundary ? state.face_solid_fraction[t.index]
                                            : state.channel_solid_fraction[t.index];
            const double a  = t.is_boundary ? 0.5 * topology.boundary_faces[t.index].length *
                                                 topology.boundary_faces[t.index].height
                                            : 0.5 * topology.channels[t.index].length *
                                                 topology.channels[t.index].height;
            solid += gk * a;
            total += a;
          }
          return total > 0 ? solid / total : 0.;
        },
        [&](unsigned c) { return state.channel_solid_fraction[c]; });
    array("length_m", minus_one, [&](unsigned c) { return topology.channels[c].length; });
    array("half_width_m",
          minus_one,
          [&](unsigned c)
          { return half_width(topology.channels[c].height, state.channel_solid_fraction[c]); });
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    file.commit();
  }
} // namespace hottear::micro
