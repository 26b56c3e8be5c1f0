#include <micro/output/atomic_file.h>
#include <micro/output/network_tables.h>

namespace hottear::micro
{
  namespace
  {
    std::string
    side_letters(const unsigned sides)
    {
      std::string letters;
      const char *names = "LRBT";
      for (unsigned s = 0; s < 4; ++s)
        if (sides & (1u << s))
          letters += names[s];
      return letters.empty() ? "-" : letters;
    }
  } // namespace

  void
  write_grains_csv(const Topology &topology, const std::string &file_name)
  {
    AtomicFile file(file_name);
    auto &out = file.stream();
    out.precision(17);
    out << "id,x_m,y_m,orientation_rad,cell_area_m2,n_corners\n";
    for (unsigned g = 0; g < topology.n_grains(); ++g)
    {
      const auto &grain = topology.grains[g];
      out << g << ',' << grain.nucleus.x() << ',' << grain.nucleus.y() << ',' << grain.orientation
          << ',' << cell_area(topology, g) << ',' << grain.corners.size() << '\n';
    }
    file.commit();
  }

  void
  write_vertices_csv(const Topology &topology, const std::string &file_name)
  {
    AtomicFile file(file_name);
    auto &out = file.stream();
    out.precision(17);
    out << "id,x_m,y_m,sides,n_grains\n";
    for (unsigned v = 0; v < topology.n_vertices(); ++v)
    {
      const auto &vertex = topology.vertices[v];
      out << v << ',' << vertex.position.x() << ',' << vertex.position.y() << ','
          << side_letters(vertex.sides) << ',' << vertex.n_grains << '\n';
    }
    file.commit();
  }

  void
  write_channels_csv(const Topology &topology,
                     const SolidState &state,
                     const std::string &file_name)
  {
    AtomicFile file(file_name);
    auto &out = file.stream();
    out.precision(17);
    out << "id,grain_a,grain_b,vertex_i,vertex_j,length_m,height_m,solid_fraction,half_width_m,"
           "normal_x,normal_y,offset_x_m,offset_y_m\n";
    for (unsigned c = 0; c < topology.n_channels(); ++c)
    {
      const auto &ch = topology.channels[c];
      const double g = state.channel_solid_fraction[c];
      out << c << ',' << ch.grains[0] << ',' << ch.grains[1] << ',' << ch.vertices[0] << ','
          << ch.vertices[1] << ',' << ch.length << ',' << ch.height << ',' << g << ','
          << half_width(ch.height, g) << ',' << ch.normal.x() << ',' << ch.normal.y() << ','
          << ch.offset.x() << ',' << ch.offset.y() << '\n';
    }
    file.commit();
  }

  void
  write_boundary_faces_csv(const Topology &topology, const std::string &file_name)
  {
    AtomicFile file(file_name);
    auto &out = file.stream();
    out.precision(17);
    out << "id,grain,side,vertex_0,vertex_1,length_m,height_m\n";
    for (unsigned f = 0; f < topology.n_boundary_faces(); ++f)
    {
      const auto &face = topology.boundary_faces[f];
      out << f << ',' << face.grain << ',' << side_name(face.side) << ',' << face.vertices[0] << ','
          << face.vertices[1] << ',' << face.length << ',' << face.height << '\n';
    }
    file.commit();
  }
} // namespace hottear::micro
