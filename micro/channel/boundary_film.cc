#include <micro/channel/boundary_film.h>

namespace hottear::micro
{
  BoundaryFilm
  boundary_film(const double h,
                const double length,
                const double viscosity,
                const Point &normal,
                const Point &tangent)
  {
    BoundaryFilm film;
    film.h           = h;
    film.length      = length;
    film.conductance = (h > 0 && length > 0) ? h * h * h / (3 * viscosity * length) : 0.;
    film.normal      = normal;
    film.tangent     = tangent;
    return film;
  }

  Eigen::Matrix4d
  film_matrix(const BoundaryFilm &film)
  {
    const double C = film.conductance, half = 0.5 * film.length, h = film.h;
    Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
    K(0, 0)           = C;
    K(0, 1)           = -C;
    K(1, 0)           = -C;
    K(1, 1)           = C;
    for (unsigned d = 0; d < 2; ++d)
    {
      const double n = film.normal[d], t = film.tangent[d];
      K(0, 2 + d) = -half * n + h * t;
      K(1, 2 + d) = -half * n - h * t;
      K(2 + d, 0) = -K(0, 2 + d);
      K(2 + d, 1) = -K(1, 2 + d);
    }
    return K;
  }

  Point
  film_sweep(const BoundaryFilm &film, const unsigned end)
  {
    return (end == 0 ? film.h : -film.h) * film.tangent;
  }
} // namespace hottear::micro
