#include "cuv/row_projector.h"

#include <cmath>

#include "cuv/linalg/sparse_cholesky.h"

namespace cuv {

RowProjector::RowProjector(const EdgeRows& rows, double alpha_weight) : rows_(rows) {
  if (rows.C.rows() == 0) {
    ok_ = true;
    return;
  }
  inverse_metric_ = Eigen::VectorXd::Ones(rows.C.cols());
  inverse_metric_.tail(rows.scales).setConstant(1 / alpha_weight);
  // C M^-1 C^T + delta I: the rows may be dependent (consistent); the small
  // shift keeps it definite and the iterated projection removes its error
  Eigen::SparseMatrix<double> CCt = rows.C * inverse_metric_.asDiagonal() * rows.C.transpose();
  double top = 0;
  for (int k = 0; k < CCt.outerSize(); ++k) top = std::max(top, CCt.coeff(k, k));
  Eigen::SparseMatrix<double> shift(CCt.rows(), CCt.cols());
  shift.setIdentity();
  CCt += 1e-10 * std::max(top, 1e-300) * shift;
  Eigen::SparseMatrix<double> lower = CCt.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cct_ = std::make_unique<SparseCholesky>("constraint projection");
  ok_ = cct_->try_factorize(lower);
}

RowProjector::~RowProjector() = default;

double RowProjector::violation(const Eigen::VectorXd& x) const {
  if (rows_.C.rows() == 0) return 0;
  return (rows_.C * x - rows_.d).cwiseAbs().maxCoeff();
}

Eigen::VectorXd RowProjector::project(const Eigen::VectorXd& dx, const Eigen::VectorXd& target) const {
  if (rows_.C.rows() == 0 || !ok_) return dx;
  Eigen::VectorXd out = dx;
  const double size = std::max(1.0, target.size() ? target.cwiseAbs().maxCoeff() : 0.0);
  for (int k = 0; k < 8; ++k) {
    const Eigen::VectorXd r = rows_.C * out - target;
    if (r.cwiseAbs().maxCoeff() <= 1e-16 * size) break;
    out -= inverse_metric_.cwiseProduct(rows_.C.transpose() * cct_->solve(r));
  }
  return out;
}

Eigen::VectorXd RowProjector::with_alpha(const MatX2d& uv) const {
  const int n = static_cast<int>(uv.rows()), s = rows_.scales;
  Eigen::VectorXd x(2 * n + s);
  x << uv.col(0), uv.col(1), Eigen::VectorXd::Ones(s);
  if (rows_.C.rows() == 0) return x;
  // alphas: least squares per column (each row holds at most one alpha)
  Eigen::VectorXd xuv = x;
  xuv.tail(s).setZero();
  const Eigen::VectorXd r0 = rows_.d - rows_.C * xuv;
  const Eigen::SparseMatrix<double> Ca = rows_.C.rightCols(s);
  const Eigen::VectorXd num = Ca.transpose() * r0;
  for (int a = 0; a < s; ++a) {
    const double den = Ca.col(a).squaredNorm();
    if (den > 0) x(2 * n + a) = num(a) / den;
  }
  return x;
}

Eigen::VectorXd RowProjector::feasible(const MatX2d& uv) const {
  Eigen::VectorXd x = with_alpha(uv);
  for (int k = 0; k < 3 && violation(x) > 1e-13; ++k) x = project(x, rows_.d);
  return x;
}

}  // namespace cuv
