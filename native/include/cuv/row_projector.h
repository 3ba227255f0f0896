#pragma once
// Keeping x = [u; v; alpha] on the step-2 constraint rows C x = d: the
// alphas of a map fitted from its UVs, and min-norm projections of a point
// or a step onto the rows, with one factorisation of C C^T.

#include <memory>

#include <Eigen/Core>

#include "cuv/edge_rows.h"
#include "cuv/types.h"

namespace cuv {

class SparseCholesky;

// Projects x = [u; v; alpha] onto C x = d (min-norm correction) with a
// factorisation of C C^T; the alphas of a map that satisfies the rows are
// recovered from its UVs by least squares first.
class RowProjector {
 public:
  // alpha_weight > 1 makes the projection move the alphas that much less
  // (min |du|^2 + |dv|^2 + alpha_weight |dalpha|^2).
  explicit RowProjector(const EdgeRows& rows, double alpha_weight = 1);
  ~RowProjector();
  bool ok() const { return ok_; }
  // x = [u; v; alpha] with the alphas fitted to uv (least squares).
  Eigen::VectorXd with_alpha(const MatX2d& uv) const;
  // with_alpha(uv), then projected onto C x = d.
  Eigen::VectorXd feasible(const MatX2d& uv) const;
  // dx - C^T (C C^T)^-1 (C dx - target)
  Eigen::VectorXd project(const Eigen::VectorXd& dx, const Eigen::VectorXd& target) const;
  double violation(const Eigen::VectorXd& x) const;

 private:
  const EdgeRows& rows_;
  std::unique_ptr<SparseCholesky> cct_;
  Eigen::VectorXd inverse_metric_;
  bool ok_ = false;
};

}  // namespace cuv
