#include "cuv/linalg/lagged_cholesky.h"

#include <algorithm>
#include <utility>

#include <Eigen/IterativeLinearSolvers>

namespace cuv {
namespace {

// An earlier matrix's factorisation as CG's preconditioner (the interface
// Eigen's iterative solvers expect; the factor is kept as it is).
struct EarlierFactor {
  const SparseCholesky* factor = nullptr;
  template <class Matrix>
  EarlierFactor& analyzePattern(const Matrix&) { return *this; }
  template <class Matrix>
  EarlierFactor& factorize(const Matrix&) { return *this; }
  template <class Matrix>
  EarlierFactor& compute(const Matrix&) { return *this; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return factor->solve(b); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

}  // namespace

LaggedCholesky::LaggedCholesky(std::string what, Settings settings)
    : factor_(std::move(what)), settings_(settings) {}

bool LaggedCholesky::factorize_current() {
  ++factorizations_;
  current_ = factor_.try_factorize(*matrix_);
  factorized_ = current_;
  lag_ = 0;
  return current_;
}

bool LaggedCholesky::set_matrix(const Eigen::SparseMatrix<double>& lower) {
  matrix_ = &lower;
  if (outer_.empty()) {
    outer_.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + lower.outerSize() + 1);
    inner_.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  }
  current_ = false;
  if (factorized_ && lag_ < settings_.max_lag && lower.rows() >= settings_.min_rows) {
    ++lag_;
    return true;
  }
  return factorize_current();
}

bool LaggedCholesky::serves(const Eigen::SparseMatrix<double>& lower) const {
  return lower.isCompressed() && static_cast<size_t>(lower.outerSize()) + 1 == outer_.size() &&
         static_cast<size_t>(lower.nonZeros()) == inner_.size() &&
         std::equal(outer_.begin(), outer_.end(), lower.outerIndexPtr()) &&
         std::equal(inner_.begin(), inner_.end(), lower.innerIndexPtr());
}

bool LaggedCholesky::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!current_) {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, EarlierFactor> cg;
    cg.preconditioner().factor = &factor_;
    cg.setTolerance(settings_.tolerance);
    cg.setMaxIterations(settings_.max_cg);
    cg.compute(*matrix_);
    x = cg.solve(b);
    cg_iterations_ += static_cast<int>(cg.iterations());
    // a preconditioner that took this long has drifted: the next matrix gets its own
    if (cg.iterations() > settings_.refresh_after) lag_ = settings_.max_lag;
    if (cg.info() == Eigen::Success && x.allFinite()) return true;
    if (!factorize_current()) return false;
  }
  x = factor_.solve(b);
  return true;
}

}  // namespace cuv
