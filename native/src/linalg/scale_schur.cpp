#include "cuv/linalg/scale_schur.h"

#include <algorithm>
#include <cmath>

#include "cuv/linalg/pattern.h"

namespace cuv {

ScaleSchur::ScaleSchur(const Eigen::SparseMatrix<double>& pattern, int m, int s)
    : m_(m), s_(s), b_from_(2 * static_cast<size_t>(s)), a_cholesky_("step 2") {
  const int* outer = pattern.outerIndexPtr();
  const int* inner = pattern.innerIndexPtr();
  if (pattern.rows() != 2 * m + s || !pattern.isCompressed()) {
    applies_ = false;
    return;
  }
  std::vector<int> a_outer(m + 1, 0), a_inner;
  int v_entries = 0;
  for (int c = 0; c < 2 * m + s; ++c) {
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      const int r = inner[k];
      if (c < m && r < m) {
        a_inner.push_back(r);
        a_from_.push_back(k);
        v_from_.push_back(entry_position(pattern, r + m, c + m));  // (the v block's alike)
        if (v_from_.back() < 0) applies_ = false;
      } else if (c < m && r < 2 * m) {
        applies_ = false;  // u and v coupled
      } else if (c < 2 * m && r < 2 * m) {
        ++v_entries;
      } else if (c < 2 * m) {
        b_from_[2 * (r - 2 * m) + (c < m ? 0 : 1)].emplace_back(c < m ? c : c - m, k);
      } else {
        d_from_.emplace_back((r - 2 * m) * s + (c - 2 * m), k);
      }
    }
    if (c < m) a_outer[c + 1] = static_cast<int>(a_inner.size());
  }
  if (v_entries != static_cast<int>(a_from_.size())) applies_ = false;
  if (!applies_) return;
  a_cholesky_.use_simplicial();  // (W's sparse solves need it)
  A_ = zero_matrix(m, a_outer, a_inner);
}

void ScaleSchur::analyse() { a_cholesky_.analyse(A_); }

bool ScaleSchur::factorize_a(const Eigen::SparseMatrix<double>& M) {
  const double* values = M.valuePtr();
  double* a = A_.valuePtr();
  for (size_t k = 0; k < a_from_.size(); ++k) {
    a[k] = values[a_from_[k]];
    const double v = values[v_from_[k]];
    if (std::abs(v - a[k]) > 1e-14 * std::max(std::abs(v), std::abs(a[k]))) return false;
  }
  return a_split_ ? a_split_->try_factorize(A_) : a_cholesky_.try_factorize(A_);
}

void ScaleSchur::split_a(std::unique_ptr<SplitCholesky> split) {
  a_split_ = std::move(split);
  a_cholesky_.release();  // (the halves' factors take its place in memory)
}

CholeskyStats ScaleSchur::stats() const {
  CholeskyStats s = a_cholesky_.stats();
  if (a_split_) s.add(a_split_->stats());
  return s;
}

bool ScaleSchur::complete(const Eigen::SparseMatrix<double>& M) {
  const double* values = M.valuePtr();
  // W = L^-1 P B, column by column (the factor, or split_a's sides, simplicial)
  w_.assign(b_from_.size(), Sparse());
  Sparse b;
  for (size_t j = 0; j < b_from_.size(); ++j) {
    b.clear();
    for (const auto& [row, k] : b_from_[j]) b.emplace_back(row, values[k]);
    if (b.empty()) continue;
    const bool solved = a_split_ ? a_split_->forward_sparse(b, w_[j]) : a_cholesky_.forward_sparse(b, w_[j]);
    if (!solved) return false;
  }
  // S = D - sum over the coordinates of W^T W (a scale's u and v columns
  // meet only their own coordinate's)
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(s_, s_);
  for (const auto& [ab, k] : d_from_) {
    S(ab / s_, ab % s_) += values[k];
    if (ab / s_ != ab % s_) S(ab % s_, ab / s_) += values[k];
  }
  std::vector<double> scattered(static_cast<size_t>(m_), 0.0);
  for (int a = 0; a < s_; ++a)
    for (int axis = 0; axis < 2; ++axis) {
      const Sparse& wa = w_[2 * a + axis];
      for (const auto& [r, x] : wa) scattered[r] = x;
      for (int c = 0; c <= a; ++c) {
        double dot = 0;
        for (const auto& [r, x] : w_[2 * c + axis]) dot += scattered[r] * x;
        S(a, c) -= dot;
        if (c != a) S(c, a) -= dot;
      }
      for (const auto& [r, x] : wa) scattered[r] = 0;
    }
  s_llt_.compute(S);
  return s_llt_.info() == Eigen::Success;
}

Eigen::VectorXd ScaleSchur::solve(const Eigen::VectorXd& r) const {
  Eigen::MatrixXd uv(m_, 2);
  uv.col(0) = r.head(m_);
  uv.col(1) = r.segment(m_, m_);
  Eigen::MatrixXd y = a_split_ ? a_split_->forward(uv) : a_cholesky_.forward(uv);
  Eigen::VectorXd t = r.tail(s_);
  for (int a = 0; a < s_; ++a)
    for (int axis = 0; axis < 2; ++axis)
      for (const auto& [row, x] : w_[2 * a + axis]) t(a) -= x * y(row, axis);
  const Eigen::VectorXd alpha = s_llt_.solve(t);
  for (int a = 0; a < s_; ++a)
    for (int axis = 0; axis < 2; ++axis)
      for (const auto& [row, x] : w_[2 * a + axis]) y(row, axis) -= x * alpha(a);
  const Eigen::MatrixXd xy = a_split_ ? a_split_->backward(y) : a_cholesky_.backward(y);
  Eigen::VectorXd out(2 * m_ + s_);
  out << xy.col(0), xy.col(1), alpha;
  return out;
}

}  // namespace cuv
