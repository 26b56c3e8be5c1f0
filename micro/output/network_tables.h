#pragma once

#include <micro/solid/solid_state.h>
#include <micro/topology/topology.h>

#include <string>

namespace hottear::micro
{
  /**
   * The grain network as CSV tables (units in the headers):
   * - grains:   id,x_m,y_m,orientation_rad,cell_area_m2,n_corners
   * - vertices: id,x_m,y_m,sides,n_grains (sides: L,R,B,T letters, '-' inside)
   * - channels: id,grain_a,grain_b,vertex_i,vertex_j,length_m,height_m,
   *             solid_fraction,half_width_m,normal_x,normal_y,offset_x_m,offset_y_m
   * - boundary faces: id,grain,side,vertex_0,vertex_1,length_m,height_m
   */
  void
  write_grains_csv(const Topology &topology, const std::string &file_name);
  void
  write_vertices_csv(const Topology &topology, const std::string &file_name);
  void
  write_channels_csv(const Topology &topology,
                     const SolidState &state,
                     const std::string &file_name);
  void
  write_boundary_faces_csv(const Topology &topology, const std::string &file_name);
} // namespace hottear::micro
