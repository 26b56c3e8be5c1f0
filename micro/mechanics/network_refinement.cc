// Iterative refinement of NetworkSystem's solutions (docs/theory.md
// section 7, "Balances, checked after every solve").

#include <micro/mechanics/network_system.h>

#include <algorithm>
#include <cmath>

namespace hottear::micro
{
  double
  NetworkSystem::componentwise_residual(const Eigen::VectorXd &rhs,
                                        const Eigen::VectorXd &x,
                                        Eigen::VectorXd &residual)
  {
    residual                   = rhs;
    Eigen::VectorXd &magnitude = work.refinement_magnitude;
    magnitude                  = rhs.cwiseAbs();
    for (int q = 0; q < matrix.outerSize(); ++q)
      for (Eigen::SparseMatrix<double>::InnerIterator entry(matrix, q); entry; ++entry)
      {
        residual[entry.row()] -= entry.value() * x[q];
        magnitude[entry.row()] += std::abs(entry.value() * x[q]);
      }
    double omega = 0;
    for (Eigen::Index i = 0; i < residual.size(); ++i)
      if (magnitude[i] > 0)
        omega = std::max(omega, std::abs(residual[i]) / magnitude[i]);
    return omega;
  }

  void
  NetworkSystem::refine(const Eigen::VectorXd &rhs, Eigen::VectorXd &x, NetworkSolution &solution)
  {
    // Near locking the pressures span ten orders of magnitude (films at
    // d/2 against open ones): the normwise backward error stays at 1e-17
    // while the rows of the small pressures are wrong in their sixth digit
    // (measured: mass balance 3e-6). Fixed-precision iterative refinement
    // with the kept factorization drives the componentwise (Oettli-Prager)
    // backward error, which the balances measure row by row, to round-off.
    Eigen::VectorXd &residual = work.residual, &correction = work.correction;
    double omega                                  = componentwise_residual(rhs, x, residual);
    solution.refinement_steps                     = 0;
    solution.initial_componentwise_backward_error = omega;
    for (unsigned k = 0;
         k < parameters.max_refinement_steps && omega > parameters.refinement_target;
         ++k)
    {
      solver.solve(residual, correction);
      Eigen::VectorXd &candidate = work.candidate;
      candidate                  = x + correction;
      const double next          = componentwise_residual(rhs, candidate, work.candidate_residual);
      if (!(next < omega)) // stagnation: keep the better iterate
        break;
      x.swap(candidate);
      residual.swap(work.candidate_residual);
      omega = next;
      ++solution.refinement_steps;
    }
    solution.componentwise_backward_error = omega;
  }

} // namespace hottear::micro
