#include "cuv/linalg/sparse_qr.h"

#include <SuiteSparseQR.hpp>

#include "cuv/linalg/checks.h"

namespace cuv {
namespace {

// Owns a cholmod_common for SPQR's 64-bit-index interface.
struct CholmodLongContext {
  cholmod_common cc;
  CholmodLongContext() { cholmod_l_start(&cc); }
  ~CholmodLongContext() { cholmod_l_finish(&cc); }
};

}  // namespace

Eigen::VectorXd min_norm_solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                               const std::string& what) {
  check_finite(A, what + " matrix");
  check_finite(b, what + " right-hand side");
  CholmodLongContext ctx;
  cholmod_common* cc = &ctx.cc;

  Eigen::SparseMatrix<double> Ac = A;
  Ac.makeCompressed();
  cholmod_sparse* As = cholmod_l_allocate_sparse(Ac.rows(), Ac.cols(), Ac.nonZeros(), 1, 1, 0,
                                                 CHOLMOD_REAL, cc);
  cholmod_dense* Bd = cholmod_l_allocate_dense(b.size(), 1, b.size(), CHOLMOD_REAL, cc);
  if (!As || !Bd) {
    cholmod_l_free_sparse(&As, cc);
    cholmod_l_free_dense(&Bd, cc);
    throw SolverError(what + ": out of memory");
  }
  auto* Ap = static_cast<SuiteSparse_long*>(As->p);
  auto* Ai = static_cast<SuiteSparse_long*>(As->i);
  auto* Ax = static_cast<double*>(As->x);
  for (Eigen::Index j = 0; j <= Ac.cols(); ++j) Ap[j] = Ac.outerIndexPtr()[j];
  for (Eigen::Index k = 0; k < Ac.nonZeros(); ++k) {
    Ai[k] = Ac.innerIndexPtr()[k];
    Ax[k] = Ac.valuePtr()[k];
  }
  std::copy(b.data(), b.data() + b.size(), static_cast<double*>(Bd->x));

  cholmod_dense* X =
      SuiteSparseQR_min2norm<double>(SPQR_ORDERING_DEFAULT, SPQR_DEFAULT_TOL, As, Bd, cc);
  const int status = cc->status;
  Eigen::VectorXd x;
  if (X && status >= CHOLMOD_OK) {
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<double*>(X->x), A.cols());
  }
  cholmod_l_free_dense(&X, cc);
  cholmod_l_free_sparse(&As, cc);
  cholmod_l_free_dense(&Bd, cc);
  if (x.size() != A.cols()) {
    throw SolverError(what + ": SuiteSparseQR failed (status " + std::to_string(status) + ")");
  }
  check_finite(x, what + " solution");
  return x;
}

}  // namespace cuv
