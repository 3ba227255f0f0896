#pragma once
// Minimum-norm solution of an underdetermined sparse system by
// SuiteSparseQR (SPQR headers stay in the .cpp).

#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace cuv {

// argmin ||x|| subject to A x = b (least squares if inconsistent). Throws
// SolverError naming `what` with SPQR's status on failure.
Eigen::VectorXd min_norm_solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                               const std::string& what);

}  // namespace cuv
