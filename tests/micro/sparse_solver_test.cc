// SparseSolver: every backend (MUMPS, KLU, UMFPACK) in both symmetry modes on
// saddle-point systems shaped like the RVE's, singular and malformed input.

#include <micro/solver/sparse_solver.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace hottear::micro;

namespace
{
  using SparseMatrix = Eigen::SparseMatrix<double>;
  using Triplet      = Eigen::Triplet<double>;

  struct Case
  {
    SolverBackend backend;
    MatrixSymmetry symmetry;
  };

  std::string
  case_name(const testing::TestParamInfo<Case> &info)
  {
    return to_string(info.param.backend) +
           (info.param.symmetry == MatrixSymmetry::symmetric_indefinite ? "_symmetric"
                                                                        : "_unsymmetric");
  }

  SolverSettings
  settings_for(const Case &c, const bool backend_scaling = true)
  {
    SolverSettings s;
    s.backend         = c.backend;
    s.symmetry        = c.symmetry;
    s.backend_scaling = backend_scaling;
    return s;
  }

  /** Adds a weighted graph Laplacian on unknowns [offset, offset + n) and a diagonal shift. */
  void
  add_laplacian(const unsigned offset,
                const unsigned n,
                const unsigned n_neighbours,
                const double sign,
                std::mt19937 &random,
                std::vector<Triplet> &triplets)
  {
    std::uniform_int_distribution<unsigned> node(0, n - 1);
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    for (unsigned i = 0; i < n; ++i)
    {
      triplets.emplace_back(offset + i, offset + i, sign * 0.2 * weight(random));
      for (unsigned k = 0; k < n_neighbours; ++k)
      {
        const unsigned j = node(random);
        if (j == i)
          continue;
        const double w = sign * weight(random);
        triplets.emplace_back(offset + i, offset + i, w);
        triplets.emplace_back(offset + j, offset + j, w);
        triplets.emplace_back(offset + i, offset + j, -w);
        triplets.emplace_back(offset + j, offset + i, -w);
      }
    }
  }

  /**
   * The RVE's block shape [-P B; B^T V]: P (n_p pressures) and V (n_v
   * velocities) SPD graph Laplacians scaled by @p p_scale and @p v_scale, B
   * a random coupling. With @p graded, a random symmetric diagonal scaling
   * 10^[-1.5, 1.5] spreads the entries over about 1e-3..1e3.
   */
  SparseMatrix
  saddle_point_matrix(const unsigned n_p,
                      const unsigned n_v,
                      const unsigned seed,
                      const double p_scale = 1,
                      const double v_scale = 1,
                      const bool graded    = true)
  {
    std::mt19937 random(seed);
    std::vector<Triplet> p_block, v_block, triplets;
    add_laplacian(0, n_p, 3, -1, random, p_block);
    add_laplacian(n_p, n_v, 5, 1, random, v_block);
    for (const Triplet &t : p_block)
      triplets.emplace_back(t.row(), t.col(), p_scale * t.value());
    for (const Triplet &t : v_block)
      triplets.emplace_back(t.row(), t.col(), v_scale * t.value());
    std::uniform_int_distribution<unsigned> velocity(n_p, n_p + n_v - 1);
    std::uniform_real_distribution<double> coupling(-0.5, 0.5);
    for (unsigned i = 0; i < n_p; ++i)
      for (unsigned k = 0; k < 4; ++k)
      {
        const unsigned j = velocity(random);
        const double b   = coupling(random);
        triplets.emplace_back(i, j, b);
        triplets.emplace_back(j, i, b);
      }
    SparseMatrix matrix(n_p + n_v, n_p + n_v);
    matrix.setFromTriplets(triplets.begin(), triplets.end());
    if (graded)
    {
      std::uniform_real_distribution<double> exponent(-1.5, 1.5);
      Eigen::VectorXd s(n_p + n_v);
      for (Eigen::Index k = 0; k < s.size(); ++k)
        s[k] = std::pow(10., exponent(random));
      matrix = s.asDiagonal() * matrix * s.asDiagonal();
    }
    matrix.makeCompressed();
    return matrix;
  }

  /** The standard test system: 500 unknowns (200 pressures, 300 velocities). */
  SparseMatrix
  test_matrix(const unsigned seed = 1)
  {
    return saddle_point_matrix(200, 300, seed);
  }

  Eigen::VectorXd
  random_vector(const Eigen::Index n, const unsigned seed)
  {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> value(-1, 1);
    Eigen::VectorXd v(n);
    for (Eigen::Index k = 0; k < n; ++k)
      v[k] = value(random);
    return v;
  }

  /** Reference solution with Eigen's SparseLU (independent of the three backends). */
  Eigen::VectorXd
  reference_solution(const SparseMatrix &matrix, const Eigen::VectorXd &rhs)
  {
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(matrix);
    EXPECT_EQ(lu.info(), Eigen::Success);
    return lu.solve(rhs);
  }

  double
  relative_difference(const Eigen::VectorXd &x, const Eigen::VectorXd &y)
  {
    return (x - y).lpNorm<Eigen::Infinity>() / y.lpNorm<Eigen::Infinity>();
  }

  /** @p matrix with unknown @p copy made identical to unknown @p original (row and column). */
  SparseMatrix
  with_identical_unknowns(const SparseMatrix &matrix, const unsigned original, const unsigned copy)
  {
    Eigen::MatrixXd dense = matrix.toDense();
    dense.row(copy)       = dense.row(original);
    dense.col(copy)       = dense.col(original);
    SparseMatrix result   = dense.sparseView();
    result.makeCompressed();
    return result;
  }

  /** The index the SolverError thrown by factorizing @p matrix names (fails if none is thrown). */
  unsigned
  failing_unknown(SparseSolver &solver, const SparseMatrix &matrix, std::string *message = nullptr)
  {
    try
    {
      solver.factorize(matrix);
    }
    catch (const SolverError &e)
    {
      if (message != nullptr)
        *message = e.what();
      return e.unknown();
    }
    ADD_FAILURE() << "factorize did not throw SolverError";
    return SolverError::invalid_unknown;
  }

  const std::vector<Case> all_cases = {
    { SolverBackend::mumps, MatrixSymmetry::symmetric_indefinite },
    { SolverBackend::mumps, MatrixSymmetry::unsymmetric },
    { SolverBackend::klu, MatrixSymmetry::symmetric_indefinite },
    { SolverBackend::klu, MatrixSymmetry::unsymmetric },
    { SolverBackend::umfpack, MatrixSymmetry::symmetric_indefinite },
    { SolverBackend::umfpack, MatrixSymmetry::unsymmetric },
  };

  class SparseSolverBackend : public testing::TestWithParam<Case>
  {
  };
} // namespace

TEST_P(SparseSolverBackend, SolvesSaddlePointSystem)
{
  const SparseMatrix matrix       = test_matrix();
  const Eigen::VectorXd rhs       = random_vector(matrix.rows(), 2);
  const Eigen::VectorXd reference = reference_solution(matrix, rhs);
  for (const bool backend_scaling : { true, false })
  {
    SCOPED_TRACE(backend_scaling ? "backend scaling" : "no backend scaling");
    SparseSolver solver(settings_for(GetParam(), backend_scaling));
    solver.factorize(matrix);
    const Eigen::VectorXd x = solver.solve(rhs);
    const auto &s           = solver.statistics();
    EXPECT_EQ(s.backend, to_string(GetParam().backend));
    EXPECT_EQ(s.n_analyses, 1u);
    EXPECT_EQ(s.n_factorizations, 1u);
    EXPECT_EQ(s.n_solves, 1u);
    EXPECT_LT(s.last_backward_error, 1e-13);
    EXPECT_EQ(s.max_backward_error, s.last_backward_error);
    EXPECT_LT(s.last_componentwise_backward_error, 1e-11);
    EXPECT_GE(s.last_componentwise_backward_error, s.last_backward_error);
    EXPECT_GE(s.last_delayed_pivots, 0);
    EXPECT_GT(s.analysis_seconds + s.factorization_seconds + s.solve_seconds, 0.);
    EXPECT_LT(relative_difference(x, reference), 1e-10);

    // A second right-hand side with the same factorization.
    const Eigen::VectorXd rhs2 = random_vector(matrix.rows(), 3);
    EXPECT_LT(relative_difference(solver.solve(rhs2), reference_solution(matrix, rhs2)), 1e-10);
    EXPECT_EQ(solver.statistics().n_solves, 2u);
    EXPECT_EQ(solver.statistics().n_factorizations, 1u);
  }
}

TEST_P(SparseSolverBackend, BadlyScaledSystemGivesFiniteSolutionOrError)
{
  // The unscaled RVE: pressure block ~1e-15, velocity block ~1e5.
  const SparseMatrix matrix = saddle_point_matrix(200, 300, 4, 1e-15, 1e5, false);
  const Eigen::VectorXd rhs = random_vector(matrix.rows(), 5);
  for (const bool backend_scaling : { true, false })
  {
    SCOPED_TRACE(backend_scaling ? "backend scaling" : "no backend scaling");
    SparseSolver solver(settings_for(GetParam(), backend_scaling));
    try
    {
      solver.factorize(matrix);
      const Eigen::VectorXd x = solver.solve(rhs);
      EXPECT_TRUE(x.allFinite());
      EXPECT_TRUE(std::isfinite(solver.statistics().last_backward_error));
      EXPECT_TRUE(std::isfinite(solver.statistics().last_componentwise_backward_error));
    }
    catch (const SolverError &e)
    {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
}

TEST_P(SparseSolverBackend, SamePatternReusesAnalysis)
{
  const SparseMatrix first = test_matrix(1);
  SparseMatrix second      = first;
  std::mt19937 random(6);
  std::uniform_real_distribution<double> factor(0.5, 2.0);
  // New values on the same pattern, kept symmetric: scale entry (i, j) and (j, i) alike.
  for (int j = 0; j < second.outerSize(); ++j)
    for (SparseMatrix::InnerIterator entry(second, j); entry; ++entry)
      if (entry.row() <= j)
      {
        const double f = factor(random);
        entry.valueRef() *= f;
        if (entry.row() != j)
          second.coeffRef(j, entry.row()) *= f;
      }
  ASSERT_EQ(second.nonZeros(), first.nonZeros());

  const Eigen::VectorXd rhs = random_vector(first.rows(), 7);
  SparseSolver solver(settings_for(GetParam()));
  solver.factorize(first);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference_solution(first, rhs)), 1e-10);
  solver.factorize(second);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference_solution(second, rhs)), 1e-10);
  solver.factorize(first);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference_solution(first, rhs)), 1e-10);
  EXPECT_EQ(solver.statistics().n_analyses, 1u);
  EXPECT_EQ(solver.statistics().n_factorizations, 3u);
  EXPECT_LT(solver.statistics().max_backward_error, 1e-13);
}

TEST_P(SparseSolverBackend, NewPatternIsAnalysedAgain)
{
  const SparseMatrix first = test_matrix(1);
  SparseMatrix second      = first;
  // One more symmetric coupling between two pressures that were not coupled.
  unsigned i = 0, j = 1;
  while (first.coeff(i, j) != 0)
    ++j;
  second.coeffRef(i, j) = 1e-2;
  second.coeffRef(j, i) = 1e-2;
  second.makeCompressed();
  const SparseMatrix smaller = saddle_point_matrix(100, 150, 8);

  const Eigen::VectorXd rhs = random_vector(first.rows(), 9);
  SparseSolver solver(settings_for(GetParam()));
  solver.factorize(first);
  solver.solve(rhs);
  solver.factorize(second);
  EXPECT_EQ(solver.statistics().n_analyses, 2u);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference_solution(second, rhs)), 1e-10);
  solver.factorize(smaller);
  EXPECT_EQ(solver.statistics().n_analyses, 3u);
  const Eigen::VectorXd rhs_smaller = random_vector(smaller.rows(), 10);
  EXPECT_LT(
      relative_difference(solver.solve(rhs_smaller), reference_solution(smaller, rhs_smaller)),
      1e-10);
  EXPECT_EQ(solver.statistics().n_factorizations, 3u);
}

// A borrowed matrix (no copy) gives the same solutions, backward errors and
// analysis reuse as a copied one, also when it is rewritten in place between
// factorizations and when borrowed and copied calls alternate.
TEST_P(SparseSolverBackend, BorrowedMatrixMatchesCopiedOne)
{
  SparseMatrix matrix       = test_matrix(1);
  const SparseMatrix copy   = matrix;
  const Eigen::VectorXd rhs = random_vector(matrix.rows(), 11);
  SparseSolver copying(settings_for(GetParam())), borrowing(settings_for(GetParam()));
  copying.factorize(copy);
  borrowing.factorize_borrowed(matrix);
  const Eigen::VectorXd x = copying.solve(rhs);
  Eigen::VectorXd y;
  borrowing.solve(rhs, y);
  EXPECT_LT(relative_difference(y, x), 1e-14);
  EXPECT_DOUBLE_EQ(borrowing.statistics().last_backward_error,
                   copying.statistics().last_backward_error);

  // New values in place (same pattern): refactorized, not analysed again;
  // the solve's backward error is against the new values.
  matrix.coeffs() *= 3;
  borrowing.factorize_borrowed(matrix);
  borrowing.solve(rhs, y);
  EXPECT_LT(relative_difference(y, x / 3), 1e-12);
  EXPECT_LT(borrowing.statistics().last_backward_error, 1e-14);
  borrowing.factorize(copy);
  EXPECT_LT(relative_difference(borrowing.solve(rhs), x), 1e-12);
  EXPECT_EQ(borrowing.statistics().n_analyses, 1u);
  EXPECT_EQ(borrowing.statistics().n_factorizations, 3u);

  // A new pattern in the borrowed matrix is analysed again.
  unsigned i = 0, j = 1;
  while (matrix.coeff(i, j) != 0)
    ++j;
  matrix.coeffRef(i, j) = 1e-2;
  matrix.coeffRef(j, i) = 1e-2;
  matrix.makeCompressed();
  borrowing.factorize_borrowed(matrix);
  EXPECT_EQ(borrowing.statistics().n_analyses, 2u);
  borrowing.solve(rhs, y);
  EXPECT_LT(relative_difference(y, reference_solution(matrix, rhs)), 1e-10);

  // The same number of nonzeros in other places (the coupling moved from
  // (i, j) to (i, k)) is a new pattern too.
  std::vector<Eigen::Triplet<double>> entries;
  unsigned k = j + 1;
  while (matrix.coeff(i, k) != 0)
    ++k;
  for (int c = 0; c < matrix.outerSize(); ++c)
    for (SparseMatrix::InnerIterator entry(matrix, c); entry; ++entry)
    {
      const auto moved = [&](const int index) { return index == int(j) ? int(k) : index; };
      const bool coupling = (entry.row() == int(i) && c == int(j)) || (entry.row() == int(j) && c == int(i));
      entries.emplace_back(coupling ? moved(entry.row()) : entry.row(), coupling ? moved(c) : c, entry.value());
    }
  SparseMatrix moved(matrix.rows(), matrix.cols());
  moved.setFromTriplets(entries.begin(), entries.end());
  ASSERT_EQ(moved.nonZeros(), matrix.nonZeros());
  borrowing.factorize_borrowed(moved);
  EXPECT_EQ(borrowing.statistics().n_analyses, 3u);
  borrowing.solve(rhs, y);
  EXPECT_LT(relative_difference(y, reference_solution(moved, rhs)), 1e-10);
}

TEST_P(SparseSolverBackend, UnknownWithoutEntriesIsNamed)
{
  const unsigned lonely = 17;
  SparseMatrix matrix   = test_matrix();
  matrix.prune([&](const Eigen::Index row, const Eigen::Index col, double)
               { return row != lonely && col != lonely; });
  SparseSolver solver(settings_for(GetParam()));
  std::string message;
  EXPECT_EQ(failing_unknown(solver, matrix, &message), lonely);
  EXPECT_NE(message.find("singular matrix, column 17 has no nonzero entry"), std::string::npos)
      << message;
  EXPECT_THROW(solver.solve(random_vector(matrix.rows(), 11)), SolverError);
}

TEST_P(SparseSolverBackend, ZeroValuedUnknownIsNamed)
{
  // The pattern keeps the entries, their values are zero.
  const unsigned zero = 321;
  SparseMatrix matrix = test_matrix();
  for (int j = 0; j < matrix.outerSize(); ++j)
    for (SparseMatrix::InnerIterator entry(matrix, j); entry; ++entry)
      if (entry.row() == zero || j == static_cast<int>(zero))
        entry.valueRef() = 0;
  SparseSolver solver(settings_for(GetParam()));
  EXPECT_EQ(failing_unknown(solver, matrix), zero);
}

TEST_P(SparseSolverBackend, IdenticalUnknownsThrow)
{
  // Unknowns 40 and 90 (two pressures) get identical rows and columns.
  const unsigned original = 40, copy = 90;
  const SparseMatrix singular = with_identical_unknowns(test_matrix(), original, copy);
  SparseSolver solver(settings_for(GetParam()));
  std::string message;
  const unsigned unknown = failing_unknown(solver, singular, &message);
  EXPECT_NE(message.find("factorization failed"), std::string::npos) << message;
  EXPECT_NE(message.find("singular"), std::string::npos) << message;
  // KLU and MUMPS name one of the two; UMFPACK names the column where its
  // elimination met an exact zero pivot, which can be any unknown.
  if (GetParam().backend == SolverBackend::umfpack)
  {
    EXPECT_LT(unknown, singular.rows()) << message;
  }
  else
  {
    EXPECT_TRUE(unknown == original || unknown == copy) << message;
  }
  EXPECT_THROW(solver.solve(random_vector(singular.rows(), 12)), SolverError);
}

TEST_P(SparseSolverBackend, SingularValuesOnAnalysedPatternThrowAndRecover)
{
  // The same pattern, first nonsingular, then singular, then nonsingular
  // again: KLU refactorizes with its old pivots in between, MUMPS and
  // UMFPACK keep their analysis.
  const unsigned original = 40, copy = 90;
  const SparseMatrix singular = with_identical_unknowns(test_matrix(), original, copy);
  SparseMatrix regular        = singular;
  regular.coeffRef(copy, copy) *= 1.5;
  const Eigen::VectorXd rhs = random_vector(singular.rows(), 13);

  SparseSolver solver(settings_for(GetParam()));
  solver.factorize(regular);
  const Eigen::VectorXd reference = reference_solution(regular, rhs);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference), 1e-9);
  EXPECT_THROW(solver.factorize(singular), SolverError);
  EXPECT_THROW(solver.solve(rhs), SolverError);
  solver.factorize(regular);
  EXPECT_LT(relative_difference(solver.solve(rhs), reference), 1e-9);
  EXPECT_EQ(solver.statistics().n_analyses, 1u);
  EXPECT_EQ(solver.statistics().n_factorizations, 2u);
}

TEST_P(SparseSolverBackend, NonFiniteInputIsNamed)
{
  SparseMatrix matrix = test_matrix();
  const double nan    = std::numeric_limits<double>::quiet_NaN();
  SparseSolver solver(settings_for(GetParam()));
  solver.factorize(matrix);
  Eigen::VectorXd rhs = random_vector(matrix.rows(), 20);
  rhs[33]             = nan;
  try
  {
    solver.solve(rhs);
    ADD_FAILURE() << "no SolverError";
  }
  catch (const SolverError &e)
  {
    EXPECT_EQ(e.unknown(), 33u);
    EXPECT_NE(std::string(e.what()).find("non-finite right-hand side entry 33"), std::string::npos)
        << e.what();
  }

  // A symmetric pair of entries, so that the debug symmetry check passes.
  const int column             = 7;
  const int row                = matrix.innerIndexPtr()[matrix.outerIndexPtr()[column]];
  matrix.coeffRef(row, column) = std::numeric_limits<double>::infinity();
  matrix.coeffRef(column, row) = std::numeric_limits<double>::infinity();
  const unsigned first_column  = std::min(row, column);
  std::string message;
  EXPECT_EQ(failing_unknown(solver, matrix, &message), first_column);
  EXPECT_NE(message.find("non-finite matrix entry"), std::string::npos) << message;
}

TEST_P(SparseSolverBackend, NonSquareMatrixThrows)
{
  SparseMatrix rectangular(5, 4);
  rectangular.insert(0, 0) = 1;
  SparseSolver solver(settings_for(GetParam()));
  try
  {
    solver.factorize(rectangular);
    ADD_FAILURE() << "no SolverError";
  }
  catch (const SolverError &e)
  {
    EXPECT_NE(std::string(e.what()).find("not square (5 rows, 4 columns)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(solver.factorize(SparseMatrix(0, 0)), SolverError);
}

TEST_P(SparseSolverBackend, RightHandSideSizeMismatchThrows)
{
  const SparseMatrix matrix = test_matrix();
  SparseSolver solver(settings_for(GetParam()));
  EXPECT_THROW(solver.solve(random_vector(matrix.rows(), 14)), SolverError);
  solver.factorize(matrix);
  try
  {
    solver.solve(random_vector(matrix.rows() - 1, 14));
    ADD_FAILURE() << "no SolverError";
  }
  catch (const SolverError &e)
  {
    EXPECT_NE(std::string(e.what()).find("right-hand side has 499 entries, the matrix 500 rows"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(solver.statistics().n_solves, 0u);
}

INSTANTIATE_TEST_SUITE_P(SparseSolver,
                         SparseSolverBackend,
                         testing::ValuesIn(all_cases),
                         case_name);

TEST(SparseSolver, AllBackendsAgree)
{
  const SparseMatrix matrix = test_matrix(15);
  const Eigen::VectorXd rhs = random_vector(matrix.rows(), 16);
  std::vector<Eigen::VectorXd> solutions;
  for (const Case &c : all_cases)
  {
    SparseSolver solver(settings_for(c));
    solver.factorize(matrix);
    solutions.push_back(solver.solve(rhs));
  }
  for (std::size_t a = 0; a < solutions.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      EXPECT_LT(relative_difference(solutions[a], solutions[b]), 1e-10)
          << to_string(all_cases[a].backend) << " against " << to_string(all_cases[b].backend);
}

TEST(SparseSolver, MumpsNamesNullPivotInMessage)
{
  SolverSettings settings;
  settings.backend = SolverBackend::mumps;
  SparseSolver solver(settings);
  std::string message;
  const auto unknown =
      failing_unknown(solver, with_identical_unknowns(test_matrix(), 40, 90), &message);
  EXPECT_EQ(message.rfind("MUMPS factorization failed: ", 0), 0u) << message;
  EXPECT_NE(message.find(", first null pivot at unknown " + std::to_string(unknown)),
            std::string::npos)
      << message;
}

TEST(SparseSolver, KluNamesZeroPivotInMessage)
{
  SolverSettings settings;
  settings.backend = SolverBackend::klu;
  SparseSolver solver(settings);
  std::string message;
  const auto unknown =
      failing_unknown(solver, with_identical_unknowns(test_matrix(), 40, 90), &message);
  EXPECT_EQ(message,
            "KLU factorization failed: numerically singular matrix, first zero pivot at "
            "unknown " +
                std::to_string(unknown));
}

TEST(SparseSolver, KluRefactorizationPivotsAgainWhenUnstable)
{
  // The first values pivot on the diagonal; the second, on the same
  // pattern, make the old first pivot 1e-14: refactorizing with the old
  // pivot sequence would grow U(1,1) to 1e14 and lose 14 digits.
  auto matrix_with = [](const double a00)
  {
    std::vector<Triplet> t = { { 0, 0, a00 }, { 0, 1, 1 }, { 1, 0, 1 }, { 1, 1, 1 }, { 2, 2, 1 } };
    SparseMatrix m(3, 3);
    m.setFromTriplets(t.begin(), t.end());
    return m;
  };
  SolverSettings settings;
  settings.backend = SolverBackend::klu;
  SparseSolver solver(settings);
  const Eigen::VectorXd rhs = Eigen::Vector3d(1, 2, 3);
  solver.factorize(matrix_with(2));
  EXPECT_LT(relative_difference(solver.solve(rhs), Eigen::Vector3d(-1, 3, 3)), 1e-15);
  solver.factorize(matrix_with(1e-14));
  const Eigen::VectorXd x = solver.solve(rhs);
  EXPECT_LT(solver.statistics().last_componentwise_backward_error, 1e-15);
  EXPECT_LT(relative_difference(x, reference_solution(matrix_with(1e-14), rhs)), 1e-14);
  EXPECT_EQ(solver.statistics().n_analyses, 1u);
}

TEST(SparseSolver, ResolveBackendThresholds)
{
  SolverSettings settings;
  EXPECT_EQ(settings.backend, SolverBackend::automatic);
  const unsigned threshold = settings.automatic_threshold;
  EXPECT_EQ(resolve_backend(settings, 1), SolverBackend::klu);
  EXPECT_EQ(resolve_backend(settings, threshold - 1), SolverBackend::klu);
  EXPECT_EQ(resolve_backend(settings, threshold), SolverBackend::mumps);
  EXPECT_EQ(resolve_backend(settings, 10 * threshold), SolverBackend::mumps);
  settings.automatic_threshold = 100;
  EXPECT_EQ(resolve_backend(settings, 99), SolverBackend::klu);
  EXPECT_EQ(resolve_backend(settings, 100), SolverBackend::mumps);
  for (const SolverBackend b : { SolverBackend::mumps, SolverBackend::klu, SolverBackend::umfpack })
  {
    settings.backend = b;
    EXPECT_EQ(resolve_backend(settings, 1), b);
    EXPECT_EQ(resolve_backend(settings, 1000000), b);
  }
  EXPECT_EQ(to_string(SolverBackend::automatic), "automatic");
  EXPECT_EQ(to_string(SolverBackend::mumps), "mumps");
  EXPECT_EQ(to_string(SolverBackend::klu), "klu");
  EXPECT_EQ(to_string(SolverBackend::umfpack), "umfpack");
}

TEST(SparseSolver, AutomaticBackendFollowsSize)
{
  SolverSettings settings;
  settings.automatic_threshold = 400;
  SparseSolver solver(settings);
  EXPECT_EQ(solver.statistics().backend, "automatic");
  const SparseMatrix large = test_matrix();                     // 500 unknowns
  const SparseMatrix small = saddle_point_matrix(100, 150, 17); // 250 unknowns
  solver.factorize(large);
  EXPECT_EQ(solver.statistics().backend, "mumps");
  const Eigen::VectorXd rhs_large = random_vector(large.rows(), 18);
  EXPECT_LT(relative_difference(solver.solve(rhs_large), reference_solution(large, rhs_large)),
            1e-10);
  solver.factorize(small);
  EXPECT_EQ(solver.statistics().backend, "klu");
  const Eigen::VectorXd rhs_small = random_vector(small.rows(), 19);
  EXPECT_LT(relative_difference(solver.solve(rhs_small), reference_solution(small, rhs_small)),
            1e-10);
  EXPECT_EQ(solver.statistics().n_analyses, 2u);
  EXPECT_EQ(solver.statistics().n_factorizations, 2u);
}
