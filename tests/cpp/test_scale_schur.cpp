// The coupled step-2 system through its scales' Schur complement
// (cuv/linalg/scale_schur.h) against the same system solved densely.
#include <gtest/gtest.h>

#include <memory>

#include <Eigen/Dense>

#include "cuv/errors.h"
#include "cuv/linalg/scale_schur.h"
#include "test_support.h"

namespace cuv_test {
namespace {

// M = [A 0 Bu; 0 A Bv; Bu^T Bv^T D] over a g x g grid (lower triangle):
// each scale couples to a short run of grid vertices in each coordinate,
// as a chain's rows do. coupled_uv adds one u-v entry.
Eigen::SparseMatrix<double> coupled_system(int g, int s, bool coupled_uv = false) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(g);
  const int m = g * g;
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      for (int block = 0; block < 2; ++block)
        t.emplace_back(block * m + static_cast<int>(it.row()), block * m + c, it.value());
  for (int a = 0; a < s; ++a) {
    double column = 0;
    for (int k = 0; k < 5; ++k) {
      const int v = (a * 37 + 11 * k) % m;
      const double bu = 0.3 * std::cos(a + k), bv = 0.3 * std::sin(a + k);
      t.emplace_back(2 * m + a, v, bu);
      t.emplace_back(2 * m + a, m + v, bv);
      column += bu * bu + bv * bv;
    }
    t.emplace_back(2 * m + a, 2 * m + a, 1.0 + 50 * column);  // D: diagonally dominant
  }
  if (coupled_uv) t.emplace_back(m + 3, 2, 0.1);
  Eigen::SparseMatrix<double> M(2 * m + s, 2 * m + s);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  return M;
}

Eigen::VectorXd dense_solve(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& r) {
  const Eigen::MatrixXd L = Eigen::MatrixXd(lower);
  const Eigen::MatrixXd M = L + L.transpose() - Eigen::MatrixXd(L.diagonal().asDiagonal());
  return M.ldlt().solve(r);
}

TEST(ScaleSchur, SolvesTheCoupledSystemAsAWholeFactorisationDoes) {
  const int g = 12, s = 6, m = g * g;
  const Eigen::SparseMatrix<double> M = coupled_system(g, s);
  cuv::ScaleSchur schur(M, m, s);
  ASSERT_TRUE(schur.applies());
  ASSERT_TRUE(schur.factorize(M));
  Eigen::VectorXd r(2 * m + s);
  for (int i = 0; i < r.size(); ++i) r(i) = std::sin(0.7 * i) + 0.1 * i / r.size();
  const Eigen::VectorXd x = schur.solve(r);
  const Eigen::VectorXd expected = dense_solve(M, r);
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff());
  // new values on the same pattern: the same again
  Eigen::SparseMatrix<double> N = M;
  for (int k = 0; k < N.nonZeros(); ++k)
    if (N.innerIndexPtr()[k] >= 2 * m) N.valuePtr()[k] *= 1.5;  // B and D
  ASSERT_TRUE(schur.factorize(N));
  const Eigen::VectorXd y = schur.solve(r);
  const Eigen::VectorXd expected_y = dense_solve(N, r);
  EXPECT_LT((y - expected_y).cwiseAbs().maxCoeff(), 1e-10 * expected_y.cwiseAbs().maxCoeff());
  EXPECT_GT((y - x).cwiseAbs().maxCoeff(), 1e-3);  // (the values did change)
}

// With A in two halves side by side (its sides simplicial): the same
// solutions, before and after new values.
TEST(ScaleSchur, SolvesTheCoupledSystemWithAInTwoHalves) {
  const int g = 40, s = 6, m = g * g;
  const Eigen::SparseMatrix<double> M = coupled_system(g, s);
  cuv::ScaleSchur whole(M, m, s), halves(M, m, s);
  ASSERT_TRUE(halves.applies());
  auto split = std::make_unique<cuv::SplitCholesky>("test", true);
  ASSERT_TRUE(split->analyse(halves.a_pattern()));
  halves.split_a(std::move(split));
  EXPECT_GT(halves.split_separator(), 0);
  EXPECT_EQ(whole.split_separator(), 0);
  Eigen::VectorXd r(2 * m + s);
  for (int i = 0; i < r.size(); ++i) r(i) = std::sin(0.7 * i) + 0.1 * i / r.size();
  Eigen::SparseMatrix<double> N = M;
  for (int round = 0; round < 2; ++round) {
    ASSERT_TRUE(whole.factorize(N));
    ASSERT_TRUE(halves.factorize(N));
    const Eigen::VectorXd expected = whole.solve(r), x = halves.solve(r);
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff()) << round;
    for (int k = 0; k < N.nonZeros(); ++k)
      if (N.innerIndexPtr()[k] >= 2 * m) N.valuePtr()[k] *= 1.5;  // B and D
  }
  EXPECT_EQ(halves.stats().factorizations, 2);
}

TEST(ScaleSchur, RefusesASystemOfAnotherForm) {
  const int g = 8, s = 3, m = g * g;
  const Eigen::SparseMatrix<double> uv = coupled_system(g, s, true);
  EXPECT_FALSE(cuv::ScaleSchur(uv, m, s).applies());
  // u and v blocks alike in pattern but not in value: factorize declines
  Eigen::SparseMatrix<double> M = coupled_system(g, s);
  cuv::ScaleSchur schur(M, m, s);
  ASSERT_TRUE(schur.applies());
  for (int k = M.outerIndexPtr()[m]; k < M.outerIndexPtr()[m + 1]; ++k)
    if (M.innerIndexPtr()[k] == m) M.valuePtr()[k] += 1.0;  // v block's first diagonal entry
  EXPECT_FALSE(schur.factorize(M));
}

}  // namespace
}  // namespace cuv_test
