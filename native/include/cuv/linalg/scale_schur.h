#pragma once
// Step 2's coupled system with constraint rows, M = H + rho C^T C over
// [u (m); v (m); alpha (s)], solved by eliminating the few scale unknowns:
//   M = [A 0 Bu; 0 A Bv; Bu^T Bv^T D],
// where A (the weighted cotangent Laplacian plus rho times the chain
// edges' Laplacian) is the same for u and v, since every constraint row
// holds one coordinate of one edge. One factorisation L L^T = P A P^T
// serves both coordinates, and
//   S = D - Wu^T Wu - Wv^T Wv,  W = L^-1 P B,
// is a small dense s x s system. B's columns live on their chains'
// vertices, so each W column is a sparse forward solve (CHOLMOD's solve with
// a pattern) over the rows the chain reaches. Against factorising M whole
// (whose factor holds 2-3.2 times A's: lion 18.1M flops against 8.8M),
// the same solution to round-off.

#include <memory>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>

#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/split_cholesky.h"

namespace cuv {

class ScaleSchur {
 public:
  // pattern: M's lower triangle (compressed). applies() tells whether M
  // has the block form above (its u and v blocks apart and alike in
  // pattern); if not, nothing else may be called.
  ScaleSchur(const Eigen::SparseMatrix<double>& pattern, int m, int s);
  bool applies() const { return applies_; }

  // The symbolic analysis of A ahead (factorize() does it on its first call).
  void analyse();
  // Factorises M (same pattern); false if A or S is not positive definite,
  // or if M's u and v blocks differ in value (the caller factorises M whole).
  bool factorize(const Eigen::SparseMatrix<double>& M) { return factorize_a(M) && complete(M); }
  // The two halves: A's factorisation from M's u and v blocks, then W and S
  // from M's scale rows. A does not depend on step 1's rotations, B does:
  // Stitcher::factorize_ahead runs the first half beside step 1.
  bool factorize_a(const Eigen::SparseMatrix<double>& M);
  bool complete(const Eigen::SparseMatrix<double>& M);
  // M x = r for the last factorisation.
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const;

  // A's pattern (its lower triangle), for split_a's analysis.
  const Eigen::SparseMatrix<double>& a_pattern() const { return A_; }
  // From the next factorize_a on, A in two halves side by side (split:
  // analysed on a_pattern() with simplicial sides) instead of whole.
  void split_a(std::unique_ptr<SplitCholesky> split);
  int split_separator() const { return a_split_ ? a_split_->separator_size() : 0; }  // 0: whole

  CholeskyStats stats() const;

 private:
  using Sparse = std::vector<std::pair<int, double>>;  // (row, value)

  int m_, s_;
  bool applies_ = true;
  std::vector<int> a_from_, v_from_;  // A's values: M's u block entries, and the v block's alike
  // B's columns: per scale and coordinate (2 a + axis), (A's row, M's value index)
  std::vector<std::vector<std::pair<int, int>>> b_from_;
  std::vector<std::pair<int, int>> d_from_;  // D's lower entries: (a * s + b, M's value index)
  Eigen::SparseMatrix<double> A_;
  SparseCholesky a_cholesky_;
  std::unique_ptr<SplitCholesky> a_split_;  // A's factorisation instead of a_cholesky_, once split_a
  std::vector<Sparse> w_;   // W's columns (2 a + axis), in L's rows
  Eigen::LLT<Eigen::MatrixXd> s_llt_;
};

}  // namespace cuv
