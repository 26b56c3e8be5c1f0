#pragma once

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>

#include <macro/mechanics/mechanics_parameters.h>

#include <string>

namespace hottear::macro
{
  /**
   * Builds the displacement constraints of the metal from
   * Mechanics/Constraints: Fixed boundary ids (displacement = @p
   * boundary_displacement, zero by default), Symmetry boundary ids (normal
   * component zero; faces must be normal to a coordinate axis), Mould
   * contact (ends: metal/mould interfaces normal to x fixed; walls: every
   * metal/mould interface fixed). Lines are added on every non-artificial
   * cell, so ranks agree on the constraints of the dofs they share.
   * @p homogeneous gives the same lines with zero values (Newton updates).
   * Throws InputError for a boundary id the mesh does not have on the metal,
   * or a symmetry face not normal to an axis.
   */
  template <int dim>
  void
  make_mechanics_constraints(const MechanicsParameters::Constraints &parameters,
                             const dealii::DoFHandler<dim> &dof_handler,
                             const dealii::IndexSet &relevant_dofs,
                             const dealii::Function<dim> &boundary_displacement,
                             const bool homogeneous,
                             dealii::AffineConstraints<double> &constraints);

  /**
   * Refuses constraints that leave a rigid-body mode of the metal free
   * (before any solve, instead of a singular matrix): projects every
   * constrained metal dof onto the dim (dim + 1) / 2 rigid modes and checks
   * that they span them. Throws InputError naming the free modes and the
   * Mechanics/Constraints entries. Collective.
   */
  template <int dim>
  void
  check_rigid_body_modes(const MechanicsParameters::Constraints &parameters,
                         const dealii::DoFHandler<dim> &dof_handler,
                         const dealii::AffineConstraints<double> &constraints);
} // namespace hottear::macro
