#include <deal.II/dofs/dof_tools.h>

#include <macro/base/exceptions.h>
#include <macro/criteria/csc_tracker.h>

#include <cstdint>
#include <istream>
#include <ostream>

namespace hottear::macro
{
  using namespace dealii;

  template <int dim>
  CscTracker<dim>::CscTracker(const DoFHandler<dim> &scalar_dof_handler)
      : dof_handler(scalar_dof_handler)
  {
  }

  template <int dim>
  void
  CscTracker<dim>::initialize(const double t, const Vector &solid_fraction)
  {
    owned_dofs = dof_handler.locally_owned_dofs();
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    previous_fraction.reinit(owned_dofs, comm);
    for (const auto i : owned_dofs)
      previous_fraction(i) = solid_fraction(i);
    previous_fraction.compress(VectorOperation::insert);
    for (unsigned int k = 0; k < 3; ++k)
    {
      times[k].reinit(owned_dofs, comm);
      times[k] = -1.;
      times_ghosted[k].reinit(owned_dofs, relevant, comm);
      times_ghosted[k] = times[k];
    }
    csc_ghosted.reinit(owned_dofs, relevant, comm);
    csc_ghosted   = -1.;
    previous_time = t;
    update(t, solid_fraction);
  }

  template <int dim>
  void
  CscTracker<dim>::update(const double t, const Vector &solid_fraction)
  {
    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    Vector csc(owned_dofs, comm);
    for (const auto i : owned_dofs)
    {
      const double before = previous_fraction(i), after = solid_fraction(i);
      for (unsigned int k = 0; k < 3; ++k)
        if (times[k](i) < 0. && after >= fractions[k])
        {
          // At t = initial time a node may already be past the fraction.
          const double s = (after > before && before < fractions[k])
                               ? (fractions[k] - before) / (after - before)
                               : 1.;
          times[k](i) = previous_time + s * (t - previous_time);
        }
      previous_fraction(i) = after;
      const double t40 = times[0](i), t90 = times[1](i), t99 = times[2](i);
      csc(i)           = (t40 >= 0. && t99 >= 0. && t90 > t40) ? (t99 - t90) / (t90 - t40) : -1.;
    }
    for (unsigned int k = 0; k < 3; ++k)
    {
      times[k].compress(VectorOperation::insert);
      times_ghosted[k] = times[k];
    }
    previous_fraction.compress(VectorOperation::insert);
    csc.compress(VectorOperation::insert);
    csc_ghosted   = csc;
    previous_time = t;
  }

  template <int dim>
  void
  CscTracker<dim>::save(std::ostream &out) const
  {
    const std::uint64_t n = owned_dofs.n_elements();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    out.write(reinterpret_cast<const char *>(&previous_time), sizeof(double));
    for (const Vector *v : { &previous_fraction, &times[0], &times[1], &times[2] })
      out.write(reinterpret_cast<const char *>(v->begin()), n * sizeof(double));
  }

  template <int dim>
  void
  CscTracker<dim>::load(std::istream &in)
  {
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char *>(&n), sizeof(n));
    if (!in || n != owned_dofs.n_elements())
      throw SolverError("CSC history: " + std::to_string(n) + " nodes for a partition of " +
                        std::to_string(owned_dofs.n_elements()));
    double t = 0.;
    in.read(reinterpret_cast<char *>(&t), sizeof(double));
    for (Vector *v : { &previous_fraction, &times[0], &times[1], &times[2] })
      in.read(reinterpret_cast<char *>(v->begin()), n * sizeof(double));
    if (!in)
      throw SolverError("CSC history: the file is truncated");
    // The derived fields from the crossing times, as update() computes them.
    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    Vector csc(owned_dofs, comm);
    for (const auto i : owned_dofs)
    {
      const double t40 = times[0](i), t90 = times[1](i), t99 = times[2](i);
      csc(i) = (t40 >= 0. && t99 >= 0. && t90 > t40) ? (t99 - t90) / (t90 - t40) : -1.;
    }
    csc.compress(VectorOperation::insert);
    csc_ghosted = csc;
    for (unsigned int k = 0; k < 3; ++k)
      times_ghosted[k] = times[k];
    previous_time = t;
  }

  template class CscTracker<2>;
  template class CscTracker<3>;
} // namespace hottear::macro
