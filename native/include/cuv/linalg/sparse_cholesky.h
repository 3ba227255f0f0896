#pragma once
// Sparse Cholesky by CHOLMOD (supernodal, threaded BLAS): the symbolic
// analysis is done once for a pattern; every re-weighting iteration is a
// numeric factorisation only. CHOLMOD headers stay in the .cpp.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace cuv {

class SparseCholesky {
 public:
  explicit SparseCholesky(std::string what);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // A symmetric positive definite (lower triangle read). The first call
  // analyses the pattern; later calls must pass the same pattern.
  void factorize(const Eigen::SparseMatrix<double>& A);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string what_;
};

}  // namespace cuv
