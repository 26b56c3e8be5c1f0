#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/trilinos_vector.h>

#include <iosfwd>

namespace hottear::macro
{
  /**
   * Clyne-Davies crack susceptibility coefficient from each node's g_s(t)
   * history (docs/theory.md, eq. C3): CSC = t_V / t_R with t_V the time from
   * g_l = 0.1 to g_l = 0.01 (g_s 0.90 -> 0.99, the vulnerable period) and t_R
   * the time from g_l = 0.6 to 0.1 (g_s 0.40 -> 0.90, the stress-relief
   * period), Clyne and Davies (1981). The crossing times are interpolated
   * linearly between the steps update() sees. Nodal, on the scalar (thermal)
   * DoFHandler; -1 where a node has not passed g_s = 0.99 yet.
   */
  template <int dim> class CscTracker
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    /** Solid fractions of Clyne and Davies' three instants. */
    static constexpr double fractions[3] = { 0.4, 0.9, 0.99 };

    explicit CscTracker(const dealii::DoFHandler<dim> &scalar_dof_handler);

    /** Starts the histories at time @p t with nodal g_s (ghosted). */
    void
    initialize(const double t, const Vector &solid_fraction);

    /** Records the crossings between the previous call and time @p t. */
    void
    update(const double t, const Vector &solid_fraction);

    /** This rank's history, binary (a checkpoint); load() continues bit for bit. */
    void
    save(std::ostream &out) const;
    /** Reads what save() wrote after initialize() on the same mesh and ranks (SolverError if not). */
    void
    load(std::istream &in);

    /** Nodal CSC (ghosted), -1 where not yet defined. */
    const Vector &
    csc() const
    {
      return csc_ghosted;
    }

    /** Crossing time of fractions[k] (s, -1 if not reached), ghosted. */
    const Vector &
    crossing_time(const unsigned int k) const
    {
      return times_ghosted[k];
    }

  private:
    const dealii::DoFHandler<dim> &dof_handler;
    dealii::IndexSet owned_dofs;
    double previous_time = 0.;
    Vector previous_fraction;
    Vector times[3];
    Vector times_ghosted[3];
    Vector csc_ghosted;
  };
} // namespace hottear::macro
