#include "cuv/step_system.h"

#include <algorithm>

#include "cuv/linalg/pattern.h"

namespace cuv {

StepSystem::StepSystem(const EdgeRows& rows, const Eigen::SparseMatrix<double>& pattern) {
  using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  const Eigen::Index size = pattern.rows();
  const RowMajor by_row = rows.C;
  std::vector<char> held(size, 0), pin(by_row.rows(), 0);
  for (Eigen::Index r = 0; r < by_row.rows(); ++r)
    if (by_row.outerIndexPtr()[r + 1] - by_row.outerIndexPtr()[r] == 1) {
      held[RowMajor::InnerIterator(by_row, r).col()] = 1;
      pin[r] = 1;
    }
  index_.assign(size, -1);
  for (Eigen::Index i = 0; i < size; ++i)
    if (!held[i]) index_[i] = static_cast<int>(dof_.size()), dof_.push_back(static_cast<int>(i));
  // the other rows over the free unknowns (a step keeps C dx = 0 on them)
  std::vector<Eigen::Triplet<double>> t;
  int kept = 0;
  for (Eigen::Index r = 0; r < by_row.rows(); ++r) {
    if (pin[r]) continue;
    bool any = false;
    for (RowMajor::InnerIterator it(by_row, r); it; ++it)
      if (index_[it.col()] >= 0) t.emplace_back(kept, index_[it.col()], it.value()), any = true;
    kept += any;
  }
  C_.resize(kept, static_cast<Eigen::Index>(dof_.size()));
  C_.setFromTriplets(t.begin(), t.end());
  // the reduced lower triangle, entry by entry from the full one's (both sorted)
  const int m = static_cast<int>(dof_.size());
  std::vector<int> outer(m + 1, 0), inner;
  for (int c = 0; c < m; ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(pattern, dof_[c]); it; ++it)
      if (index_[it.row()] >= 0) {
        inner.push_back(index_[it.row()]);
        from_.push_back(static_cast<int>(&it.value() - pattern.valuePtr()));
      }
    outer[c + 1] = static_cast<int>(inner.size());
  }
  M_ = zero_matrix(m, outer, inner);
}

const Eigen::SparseMatrix<double>& StepSystem::matrix(const Eigen::SparseMatrix<double>& full) {
  for (size_t k = 0; k < from_.size(); ++k) M_.valuePtr()[k] = full.valuePtr()[from_[k]];
  return M_;
}

Eigen::VectorXd StepSystem::restrict(const Eigen::VectorXd& v) const {
  Eigen::VectorXd out(dof_.size());
  for (size_t k = 0; k < dof_.size(); ++k) out(k) = v(dof_[k]);
  return out;
}

Eigen::VectorXd StepSystem::expand(const Eigen::VectorXd& v) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(index_.size());
  for (size_t k = 0; k < dof_.size(); ++k) out(dof_[k]) = v(k);
  return out;
}

bool StepSystem::solve(LaggedCholesky& solver, FaceSystem& system, const Eigen::VectorXd& rhs, double rho,
                       Eigen::VectorXd& dx) {
  if (C_.rows()) system.add_CtC(rho);  // (a row that holds an unknown alone adds to no free entry)
  const Eigen::VectorXd b = restrict(rhs);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(C_.rows()), x = Eigen::VectorXd::Zero(b.size());
  if (!empty() && !solver.set_matrix(matrix(system.matrix()))) return false;
  for (int k = 0; k < 20 && !empty(); ++k) {
    if (!solver.solve(b - (C_.rows() ? Eigen::VectorXd(C_.transpose() * lambda) : Eigen::VectorXd::Zero(b.size())),
                      x))
      return false;
    if (C_.rows() == 0) break;
    const Eigen::VectorXd r = C_ * x;
    // (loose: the exact projection afterwards takes dx onto C dx = 0; at
    // 1e-13 constrained armadillo's largest untangling patch took 119
    // solves, here 53)
    if (r.cwiseAbs().maxCoeff() < 1e-6 * std::max(1e-300, x.cwiseAbs().maxCoeff())) break;
    lambda += rho * r;
  }
  dx = expand(x);
  return true;
}

}  // namespace cuv
