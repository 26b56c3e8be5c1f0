#pragma once

#include <micro/base/box.h>

#include <Eigen/Core>

namespace hottear::micro
{
  /**
   * The film between a boundary face and a side of the RVE whose normal
   * motion is tied to the face's grain (a symmetry plane): half of the
   * channel the grain forms with its mirror image (docs/theory.md section 6,
   * "Boundary films"). Unknowns (P_0, P_1, V_X, V_Y): the pressures at the
   * face's vertices 0 and 1 and the velocity of its grain; conjugates
   * (U_0, U_1, F_X, F_Y): the fluxes the film draws from the vertices and
   * the force of the grain on the liquid, N/m.
   *
   * With n the side's outward normal (from the face into the film) and t
   * the unit vector from vertex 0 to vertex 1, local components
   * V^n = V.n, V^t = V.t:
   *
   *     U_0 = C (P_0 - P_1) - (L_b/2) V^n + h_b V^t + (L_b/2) V_w
   *     U_1 = C (P_1 - P_0) - (L_b/2) V^n - h_b V^t + (L_b/2) V_w
   *     F^n = (L_b/2)(P_0 + P_1),   F^t = -h_b (P_0 - P_1)
   *
   * C = h_b^3/(3 mu L_b) is half the Poiseuille conductance of the full
   * channel, h_b V^t half its drag (the mirror grain slides with the grain),
   * -h_b (P_0 - P_1) the shear of the pressure-driven flow on the face, and
   * V_w the side's normal velocity (the same as V^n when the side imposes
   * it: the film keeps its width). The side is pushed by the film with
   * (L_b/2)(P_0 + P_1) n. The grain part is exactly antisymmetric apart
   * from C, like the channel element.
   */
  struct BoundaryFilm
  {
    /** Film half-width h_b = H_b (1 - sqrt g), m. */
    double h = 0;
    /** Length L_b of the solid face, m. */
    double length = 0;
    /** Conductance C = h_b^3 / (3 mu L_b), m^3/(Pa s) per m. */
    double conductance = 0;
    /** Outward normal of the side. */
    Point normal = Point::Zero();
    /** Unit vector from vertex 0 to vertex 1 of the face. */
    Point tangent = Point::Zero();
  };

  /** The film of half-width @p h on a face of length @p length (C = 0 if either is 0). */
  BoundaryFilm
  boundary_film(
      double h, double length, double viscosity, const Point &normal, const Point &tangent);

  /** The 4x4 matrix of (U_0, U_1, F_X, F_Y) over (P_0, P_1, V_X, V_Y), global frame. */
  Eigen::Matrix4d
  film_matrix(const BoundaryFilm &film);

  /**
   * Sweep vector of the film's end section at vertex @p end (0 or 1): the
   * flux a uniform velocity V of grain and side together draws from that
   * vertex is sweep . V (+h_b t at vertex 0, -h_b t at vertex 1).
   */
  Point
  film_sweep(const BoundaryFilm &film, unsigned end);
} // namespace hottear::micro
