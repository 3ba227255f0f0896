#pragma once
// A sparse symmetric positive definite system factorised in two halves,
// side by side on two threads (a nested dissection's first level, by hand:
// CHOLMOD runs one factorisation on one thread, BLAS aside).
//
// METIS's vertex separator S splits the unknowns into two sides X with no
// entry between them. Each side factorises its own
//   K_X = [H_XX  H_XS]   with S ordered last,
//         [H_SX  H_SS]
// so the last block T_X of its factor holds T_X T_X^T = H_SS - H_SX H_XX^-1 H_XS.
// The system left on S is the sum of the two less H_SS, dense (S is a few
// hundred unknowns), factorised here. A solve runs both sides forward, the
// dense system, then both sides back: the same solution as one
// factorisation of the whole, up to rounding.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/linalg/sparse_cholesky.h"

namespace cuv {

class SplitCholesky {
 public:
  using Sparse = std::vector<std::pair<int, double>>;  // (row, value)

  // simplicial_sides: each side's factorisation simplicial (forward_sparse
  // needs them so).
  explicit SplitCholesky(std::string what, bool simplicial_sides = false);
  ~SplitCholesky();
  SplitCholesky(const SplitCholesky&) = delete;
  SplitCholesky& operator=(const SplitCholesky&) = delete;

  // The pattern's split and both sides' analyses, from A's lower triangle
  // (compressed). False when the graph does not split in two (no
  // separator, or a side left empty): factorise it whole instead. Once.
  bool analyse(const Eigen::SparseMatrix<double>& A);
  // A with analyse()'s pattern; false when it is not positive definite.
  bool try_factorize(const Eigen::SparseMatrix<double>& A);
  // The same, throwing SolverError (naming `what`) instead of false.
  void factorize(const Eigen::SparseMatrix<double>& A);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

  // The factorisation as one lower triangular L = [L_0 0 0; 0 L_1 0;
  // X_0 X_1 L_S] over its own row order (side 0's rows as its factor orders
  // them, side 1's, then S's): forward(b) = L^-1 P b, backward(y) =
  // P^T L^-T y, and solve(b) = backward(forward(b)). (ScaleSchur works in
  // between.)
  Eigen::MatrixXd forward(const Eigen::MatrixXd& b) const;
  Eigen::MatrixXd backward(const Eigen::MatrixXd& y) const;
  // forward() of a sparse b (A's rows), only the rows it reaches on each
  // side (SparseCholesky::forward_sparse) and S's; false, and nothing done,
  // unless the sides are simplicial.
  bool forward_sparse(const Sparse& b, Sparse& out) const;

  // Seconds and counts of the whole (both sides and the dense system).
  const CholeskyStats& stats() const { return stats_; }
  int separator_size() const { return static_cast<int>(separator_.size()); }
  int side_size(int side) const { return sides_[side].side_rows; }

 private:
  struct Side {
    std::vector<int> rows;  // K's row -> A's row: the side's rows, then S's
    int side_rows = 0;      // rows before S
    std::vector<int> from;  // K's value k is A's value from[k]
    Eigen::SparseMatrix<double> K;
    std::unique_ptr<SparseCholesky> cholesky;
    Eigen::MatrixXd T;  // the factor's last block, S x S (lower)
    Eigen::MatrixXd G;  // T T^T
  };
  bool factorize_side(Side& side, const Eigen::SparseMatrix<double>& A);
  int offset(int side) const { return side == 0 ? 0 : sides_[0].side_rows; }  // in L's row order

  std::string what_;
  bool simplicial_sides_ = false;
  bool analysed_ = false;
  std::vector<int> separator_;                          // A's rows in S, ascending
  std::vector<int> part_, local_;  // per A row: its side (2: S), and its row in that side's K (S: in S)
  std::vector<std::array<int, 3>> separator_entries_;   // (row, column in S, A's value index), lower
  std::array<Side, 2> sides_;
  Eigen::LLT<Eigen::MatrixXd> schur_;                   // the dense system on S
  mutable CholeskyStats stats_;
};

}  // namespace cuv
