// The junction frame of NetworkSystem (docs/theory.md section 6, "Frame of
// the fluxes"): the open sides of the vertex regions on the RVE's sides,
// and the boundary films.

#include <micro/mechanics/network_system.h>
#include <micro/mechanics/side_components.h>

#include <cmath>

namespace hottear::micro
{
  BoundaryFilm
  NetworkSystem::film_of(const unsigned f) const
  {
    const BoundaryFace &face = topo.boundary_faces[f];
    const Point along =
        topo.vertices[face.vertices[1]].position - topo.vertices[face.vertices[0]].position;
    return boundary_film(half_width(face.height, solid.face_solid_fraction[f]),
                         solid_faces_.boundary_length[f],
                         parameters.material.viscosity,
                         outward_normal(face.side),
                         along.normalized());
  }

  void
  NetworkSystem::junction_terms(const BoundaryConditions &conditions,
                                const double reference,
                                Eigen::VectorXd &applied,
                                Eigen::VectorXd &rhs,
                                const std::function<void(unsigned, unsigned, int, double)> &scatter)
  {
    const unsigned n_vertices = topo.n_vertices();
    const bool symmetric      = parameters.solver.symmetry == MatrixSymmetry::symmetric_indefinite;
    work.wall_sweep.assign(n_vertices, Point::Zero());
    work.junction_sweep.assign(n_vertices, Point::Zero());
    for (unsigned v = 0; v < n_vertices; ++v)
    {
      if (!is_liquid_vertex[v] || topo.vertices[v].sides == 0)
        continue;
      // Inside the RVE the sections of a vertex's channels and bridges close
      // its region (the corners of the grains' solid polygons; not where a
      // face vanished, docs/theory.md). On a side the rest is the side
      // itself: a constrained side takes its normal part (the along-side
      // part closes), a free side is an open mouth, pressed from outside by
      // the side's pressure.
      Point open = -work.closure[v], wall = Point::Zero();
      double outside = reference, wall_flux = 0;
      bool free_side = false;
      for (const Side s : all_sides)
        if (topo.vertices[v].sides & side_bit(s))
        {
          if (conditions[s].fix_velocity)
          {
            const unsigned d = normal_component(s);
            wall[d]          = open[d];
            wall_flux += wall[d] * conditions[s].velocity;
          }
          else
          {
            free_side = true;
            outside   = conditions[s].grain_pressure;
          }
        }
      for (unsigned d = 0; d < 2; ++d)
        if (wall[d] != 0 || !free_side)
          open[d] = 0;
      work.wall_sweep[v]     = wall;
      work.junction_sweep[v] = open;
      if (row_of[v] >= 0)
        rhs[row_of[v]] -= (symmetric ? -1 : 1) * wall_flux;
      for (unsigned m = junction_start[v]; m < junction_start[v + 1]; ++m)
        for (unsigned d = 0; d < 2; ++d)
        {
          const unsigned u = n_vertices + 2 * junction_cluster[m] + d;
          const double k   = junction_weight[m] * open[d];
          scatter(v, u, junction_slots[m][d], k);
          scatter(u, v, junction_slots[m][2 + d], -k);
          // The gauge's uniform part and the outside pressure on a mouth.
          const double force = k * (reference - outside);
          applied[u] += force;
          if (row_of[u] >= 0)
            rhs[row_of[u]] += force;
        }
    }
  }

  void
  NetworkSystem::junction_balances(const BoundaryConditions &conditions,
                                   const double reference,
                                   const Eigen::VectorXd &value,
                                   const std::vector<Point> &junction_velocity,
                                   NetworkSolution &solution)
  {
    const unsigned n_vertices = topo.n_vertices();
    Eigen::VectorXd &total = work.total, &magnitude = work.magnitude;
    for (unsigned v = 0; v < n_vertices; ++v)
    {
      if (!is_liquid_vertex[v] || topo.vertices[v].sides == 0)
        continue;
      const Point &wall = work.wall_sweep[v], &open = work.junction_sweep[v];
      for (const Side s : all_sides)
        if ((topo.vertices[v].sides & side_bit(s)) && conditions[s].fix_velocity)
        {
          const unsigned d = normal_component(s);
          const double q   = wall[d] * conditions[s].velocity;
          total[v] += q;
          solution.vertex_region_rate += q;
          magnitude[v] += std::abs(q);
          // The vertex's liquid presses the side over the gap.
          solution.side_liquid_force[static_cast<unsigned>(s)] -= wall[d] * (value[v] + reference);
          solution.side_length[static_cast<unsigned>(s)] += wall[d] * outward_normal(s)[d];
        }
      const double q = open.dot(junction_velocity[v]);
      total[v] += q;
      solution.vertex_region_rate += q;
      for (unsigned m = junction_start[v]; m < junction_start[v + 1]; ++m)
        for (unsigned d = 0; d < 2; ++d)
        {
          const unsigned u = n_vertices + 2 * junction_cluster[m] + d;
          const double k   = junction_weight[m] * open[d];
          magnitude[v] += std::abs(k * value[u]);
          total[u] -= k * value[v];
          magnitude[u] += std::abs(k * value[v]);
        }
    }
  }

} // namespace hottear::micro
