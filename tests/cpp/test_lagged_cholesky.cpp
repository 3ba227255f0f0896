// Solving a run of matrices with an earlier one's factorisation as CG's
// preconditioner (lagged_cholesky.h): every solution within the tolerance,
// checked against the matrix itself; fewer factorisations than matrices
// while they change slowly, a factorisation where one changes much.
#include <gtest/gtest.h>

#include <cmath>

#include "cuv/linalg/lagged_cholesky.h"
#include "test_support.h"

namespace cuv_test {
namespace {

// grid_laplacian(g) with its diagonal scaled by 1 + change (1 + sin k): the
// same pattern, values that move with `change`, positive definite.
Eigen::SparseMatrix<double> moved(int g, double change) {
  Eigen::SparseMatrix<double> A = grid_laplacian(g);
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() == c) it.valueRef() *= 1 + change * (1 + std::sin(0.37 * c));
  A.makeCompressed();
  return A;
}

double relative_residual(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& x) {
  return (b - lower.selfadjointView<Eigen::Lower>() * x).norm() / b.norm();
}

Eigen::VectorXd right_hand_side(Eigen::Index n, double phase) {
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) b(k) = std::cos(0.11 * k + phase);
  return b;
}

// Solves `count` matrices moved(g, 0.01 k) in turn, each to `accuracy`.
void solve_slowly_moving(cuv::LaggedCholesky& solver, int g, int count, double accuracy) {
  for (int k = 0; k < count; ++k) {
    const Eigen::SparseMatrix<double> A = moved(g, 0.01 * k);
    ASSERT_TRUE(solver.set_matrix(A));
    const Eigen::VectorXd b = right_hand_side(A.rows(), k);
    Eigen::VectorXd x;
    ASSERT_TRUE(solver.solve(b, x));
    EXPECT_LT(relative_residual(A, b, x), accuracy) << k;
  }
}

TEST(LaggedCholesky, SlowlyChangingMatricesShareFactorisations) {
  const cuv::LaggedCholesky::Settings settings{4, 1e-3, 30, 30, 0};
  cuv::LaggedCholesky solver("test", settings);
  solve_slowly_moving(solver, 30, 10, settings.tolerance);
  // one factorisation, then four matrices on it, and again: 0, 5 (the lag), ...
  EXPECT_EQ(solver.factorizations(), 2);
  EXPECT_GT(solver.cg_iterations(), 0);
}

TEST(LaggedCholesky, ASolveThatTookLongFactorisesTheNextMatrix) {
  cuv::LaggedCholesky solver("test", {4, 1e-10, 50, 2, 0});  // tight: CG takes more than 2
  solve_slowly_moving(solver, 30, 6, 1e-9);
  EXPECT_EQ(solver.factorizations(), 3);  // matrices 0, 2 and 4; each next one on CG
}

TEST(LaggedCholesky, AMatrixFarFromTheFactorisedOneIsFactorised) {
  const int g = 30;
  const cuv::LaggedCholesky::Settings settings{4, 1e-8, 3, 30, 0};
  cuv::LaggedCholesky solver("test", settings);
  const Eigen::SparseMatrix<double> A = moved(g, 0), B = moved(g, 0.9);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.set_matrix(A));
  ASSERT_TRUE(solver.solve(right_hand_side(A.rows(), 0), x));
  ASSERT_TRUE(solver.set_matrix(B));  // served by A's factor, until CG falls short
  const Eigen::VectorXd b = right_hand_side(B.rows(), 1);
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_EQ(solver.factorizations(), 2);
  EXPECT_LT(relative_residual(B, b, x), 1e-12);  // B's own factorisation
}

TEST(LaggedCholesky, SmallMatricesAreAllFactorised) {
  const int g = 10;  // 100 rows
  cuv::LaggedCholesky solver("test", {4, 0.5, 20, 8, 101});
  solve_slowly_moving(solver, g, 3, 1e-12);  // each its own factorisation: exact
  EXPECT_EQ(solver.factorizations(), 3);
  EXPECT_EQ(solver.cg_iterations(), 0);
  EXPECT_TRUE(solver.serves(moved(g, 0.5)));
  EXPECT_FALSE(solver.serves(moved(g + 1, 0)));
  // the same size and count of entries, another pattern: the rows renumbered
  const Eigen::SparseMatrix<double> A = moved(g, 0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> shuffle(A.rows());
  for (int k = 0; k < A.rows(); ++k) shuffle.indices()[k] = (7 * k) % static_cast<int>(A.rows());
  const Eigen::SparseMatrix<double> full = A.selfadjointView<Eigen::Lower>();
  Eigen::SparseMatrix<double> other = Eigen::SparseMatrix<double>(shuffle * full * shuffle.transpose())
                                          .triangularView<Eigen::Lower>();
  other.makeCompressed();
  ASSERT_EQ(other.nonZeros(), A.nonZeros());
  EXPECT_FALSE(solver.serves(other));
}

TEST(LaggedCholesky, AMatrixNotPositiveDefiniteIsReportedWhenFactorised) {
  const Eigen::SparseMatrix<double> A = moved(6, 0);
  const Eigen::SparseMatrix<double> negative = -A;
  cuv::LaggedCholesky solver("test", {4, 0.5, 20, 8, 0});
  EXPECT_FALSE(solver.set_matrix(negative));  // nothing to serve it: factorised, and refused
  ASSERT_TRUE(solver.set_matrix(A));          // (factorised anew: the last one failed)
  EXPECT_EQ(solver.factorizations(), 2);
  Eigen::VectorXd x;
  const Eigen::VectorXd b = right_hand_side(A.rows(), 0);
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LT(relative_residual(A, b, x), 1e-12);
}

}  // namespace
}  // namespace cuv_test
