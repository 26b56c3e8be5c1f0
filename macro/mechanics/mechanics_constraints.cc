#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/numerics/vector_tools.h>

#include <macro/base/exceptions.h>
#include <macro/geometry/casting_geometry.h>
#include <macro/mechanics/mechanics_constraints.h>

#include <array>
#include <cmath>
#include <limits>
#include <set>

namespace hottear::macro
{
  using namespace dealii;

  namespace
  {
    std::string
    id_list(const std::vector<unsigned int> &ids)
    {
      std::string out;
      for (const unsigned int id : ids)
        out += (out.empty() ? "" : ", ") + std::to_string(id);
      return out.empty() ? "(none)" : out;
    }

    /** Boundary ids carried by faces of metal cells (the coarse mesh is on every rank). */
    template <int dim>
    std::set<types::boundary_id>
    metal_boundary_ids(const DoFHandler<dim> &dof_handler)
    {
      std::set<types::boundary_id> ids;
      for (const auto &cell : dof_handler.get_triangulation().cell_iterators_on_level(0))
        if (cell->material_id() == material_id::metal)
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              ids.insert(cell->face(f)->boundary_id());
      return ids;
    }

    /** The coordinate axis a face is normal to, or dim if none. */
    template <typename FaceIterator>
    unsigned int
    normal_axis(const FaceIterator &face, const int dim)
    {
      // An axis-normal face has all its vertices at one coordinate.
      for (int d = 0; d < dim; ++d)
      {
        bool flat = true;
        for (unsigned int v = 1; v < face->n_vertices(); ++v)
          flat = flat && std::abs(face->vertex(v)[d] - face->vertex(0)[d]) <=
                             1e-10 * face->diameter();
        if (flat)
          return d;
      }
      return dim;
    }

    template <typename Cell>
    void
    constrain_face(const Cell &cell,
                   const unsigned int f,
                   const int dim,
                   const int component,
                   AffineConstraints<double> &constraints)
    {
      const auto face = cell->face(f);
      for (unsigned int v = 0; v < face->n_vertices(); ++v)
        for (int c = 0; c < dim; ++c)
          if (component < 0 || c == component)
          {
            const auto dof = face->vertex_dof_index(v, c, cell->active_fe_index());
            if (constraints.can_store_line(dof) && !constraints.is_constrained(dof))
              constraints.add_line(dof);
          }
    }
  } // namespace

  template <int dim>
  void
  make_mechanics_constraints(const MechanicsParameters::Constraints &parameters,
                             const DoFHandler<dim> &dof_handler,
                             const IndexSet &relevant_dofs,
                             const Function<dim> &boundary_displacement,
                             const bool homogeneous,
                             AffineConstraints<double> &constraints)
  {
    const auto ids = metal_boundary_ids(dof_handler);
    const auto require = [&](const std::string &entry, const std::vector<unsigned int> &list)
    {
      for (const unsigned int id : list)
        if (ids.count(id) == 0)
        {
          std::string present;
          for (const auto i : ids)
            present += (present.empty() ? "" : ", ") + std::to_string(i);
          throw InputError("Mechanics/Constraints/" + entry + " = " + id_list(list) +
                           ": boundary id " + std::to_string(id) +
                           " is not on the metal's boundary (the metal's boundary ids are " +
                           (present.empty() ? std::string("none") : present) + ")");
        }
    };
    require("Fixed boundary ids", parameters.fixed_ids);
    require("Symmetry boundary ids", parameters.symmetry_ids);
    require("Traction boundary ids", parameters.traction_ids);

    constraints.clear();
    constraints.reinit(relevant_dofs);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);

    const Functions::ZeroFunction<dim> zero(dim);
    const Function<dim> &values = homogeneous ? static_cast<const Function<dim> &>(zero)
                                              : boundary_displacement;
    for (const unsigned int id : parameters.fixed_ids)
      VectorTools::interpolate_boundary_values(dof_handler, id, values, constraints);

    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (cell->is_artificial() || cell->material_id() != material_id::metal)
        continue;
      for (const unsigned int f : cell->face_indices())
      {
        const auto face = cell->face(f);
        if (face->at_boundary())
        {
          for (const unsigned int id : parameters.symmetry_ids)
            if (face->boundary_id() == id)
            {
              const unsigned int axis = normal_axis(face, dim);
              if (axis == dim)
                throw InputError("Mechanics/Constraints/Symmetry boundary ids = " +
                                 id_list(parameters.symmetry_ids) + ": boundary id " +
                                 std::to_string(id) +
                                 " has a face that is not normal to x, y or z");
              constrain_face(cell, f, dim, axis, constraints);
            }
        }
        else if (parameters.mould_contact != "free" &&
                 cell->neighbor(f)->material_id() == material_id::mould)
        {
          const bool end = normal_axis(face, dim) == 0;
          if (parameters.mould_contact == "walls" || end)
            constrain_face(cell, f, dim, -1, constraints);
        }
      }
    }
    constraints.close();
  }

  template <int dim>
  void
  check_rigid_body_modes(const MechanicsParameters::Constraints &parameters,
                         const DoFHandler<dim> &dof_handler,
                         const AffineConstraints<double> &constraints)
  {
    constexpr unsigned int n_modes = dim * (dim + 1) / 2;
    // Centre and size of the metal, from the coarse mesh every rank holds.
    Point<dim> low, high;
    for (unsigned int d = 0; d < dim; ++d)
    {
      low[d]  = std::numeric_limits<double>::max();
      high[d] = -std::numeric_limits<double>::max();
    }
    for (const auto &cell : dof_handler.get_triangulation().cell_iterators_on_level(0))
      if (cell->material_id() == material_id::metal)
        for (const unsigned int v : cell->vertex_indices())
          for (unsigned int d = 0; d < dim; ++d)
          {
            low[d]  = std::min(low[d], cell->vertex(v)[d]);
            high[d] = std::max(high[d], cell->vertex(v)[d]);
          }
    const Point<dim> centre = 0.5 * (low + high);
    const double size       = std::max(low.distance(high), 1e-300);

    const auto mode_component = [&](const Point<dim> &x, const unsigned int c) {
      std::array<double, n_modes> r{};
      r[c]                 = 1.;
      const Tensor<1, dim> y = (x - centre) / size;
      if constexpr (dim == 2)
        r[2] = (c == 0) ? -y[1] : y[0];
      else
      {
        // rotations about x, y, z: (0,-z,y), (z,0,-x), (-y,x,0)
        const double rot[3][3] = { { 0., -y[2], y[1] }, { y[2], 0., -y[0] }, { -y[1], y[0], 0. } };
        for (unsigned int m = 0; m < 3; ++m)
          r[3 + m] = rot[m][c];
      }
      return r;
    };

    FullMatrix<double> gram(n_modes, n_modes);
    std::set<types::global_dof_index> seen;
    const IndexSet &owned = dof_handler.locally_owned_dofs();
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == material_id::metal)
        for (const unsigned int v : cell->vertex_indices())
          for (unsigned int c = 0; c < dim; ++c)
          {
            const auto dof = cell->vertex_dof_index(v, c, cell->active_fe_index());
            if (!owned.is_element(dof) || !constraints.is_constrained(dof) ||
                !seen.insert(dof).second)
              continue;
            const auto r = mode_component(cell->vertex(v), c);
            for (unsigned int i = 0; i < n_modes; ++i)
              for (unsigned int j = 0; j < n_modes; ++j)
                gram(i, j) += r[i] * r[j];
          }
    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    Utilities::MPI::sum(gram, comm, gram);

    LAPACKFullMatrix<double> matrix(n_modes, n_modes);
    matrix = gram;
    Vector<double> eigenvalues;
    FullMatrix<double> eigenvectors;
    matrix.compute_eigenvalues_symmetric(-1., 1e300, 1e-14, eigenvalues, eigenvectors);
    static const char *names2[] = { "translation along x", "translation along y",
                                    "rotation about z" };
    static const char *names3[] = { "translation along x", "translation along y",
                                    "translation along z", "rotation about x",
                                    "rotation about y",    "rotation about z" };
    std::string free_modes;
    for (unsigned int k = 0; k < eigenvalues.size(); ++k)
      if (eigenvalues(k) < 1e-10)
      {
        std::string mode;
        for (unsigned int m = 0; m < n_modes; ++m)
          if (std::abs(eigenvectors(m, k)) > 0.3)
            mode += (mode.empty() ? "" : " + ") + std::string(dim == 2 ? names2[m] : names3[m]);
        free_modes += (free_modes.empty() ? "" : "; ") + mode;
      }
    if (!free_modes.empty())
      throw InputError(
          "Mechanics/Constraints: the metal is free to move as a rigid body (" + free_modes +
          ") with Fixed boundary ids = " + id_list(parameters.fixed_ids) +
          ", Symmetry boundary ids = " + id_list(parameters.symmetry_ids) +
          ", Mould contact = " + parameters.mould_contact +
          "; fix or symmetry-constrain boundaries that stop it (no solve was attempted)");
  }

  template void
  make_mechanics_constraints<2>(const MechanicsParameters::Constraints &,
                                const DoFHandler<2> &,
                                const IndexSet &,
                                const Function<2> &,
                                const bool,
                                AffineConstraints<double> &);
  template void
  make_mechanics_constraints<3>(const MechanicsParameters::Constraints &,
                                const DoFHandler<3> &,
                                const IndexSet &,
                                const Function<3> &,
                                const bool,
                                AffineConstraints<double> &);
  template void
  check_rigid_body_modes<2>(const MechanicsParameters::Constraints &,
                            const DoFHandler<2> &,
                            const AffineConstraints<double> &);
  template void
  check_rigid_body_modes<3>(const MechanicsParameters::Constraints &,
                            const DoFHandler<3> &,
                            const AffineConstraints<double> &);
} // namespace hottear::macro
