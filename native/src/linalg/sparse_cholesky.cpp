#include "cuv/linalg/sparse_cholesky.h"

#include <Eigen/CholmodSupport>

#include "cuv/linalg/checks.h"

namespace cuv {

struct SparseCholesky::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  bool analysed = false;
};

SparseCholesky::SparseCholesky(std::string what)
    : impl_(std::make_unique<Impl>()), what_(std::move(what)) {}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  check_finite(A, what_ + " matrix");
  if (!impl_->analysed) {
    impl_->llt.analyzePattern(A);
    if (impl_->llt.info() != Eigen::Success)
      throw SolverError(what_ + ": CHOLMOD's symbolic analysis failed");
    impl_->analysed = true;
  }
  impl_->llt.factorize(A);
  if (impl_->llt.info() != Eigen::Success) {
    const int status = impl_->llt.cholmod().status;
    throw SolverError(what_ + ": CHOLMOD could not factorise the matrix (status " +
                      std::to_string(status) +
                      (status == CHOLMOD_NOT_POSDEF ? ", not positive definite)" : ")"));
  }
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const {
  check_finite(rhs, what_ + " right-hand side");
  Eigen::MatrixXd x = impl_->llt.solve(rhs);
  if (impl_->llt.info() != Eigen::Success) throw SolverError(what_ + ": CHOLMOD's solve failed");
  check_finite(x, what_ + " solution");
  return x;
}

}  // namespace cuv
