#pragma once
// Finite checks before a factorisation and after a solve: no NaN gets into
// CHOLMOD or SPQR, and none leaves the library.

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/errors.h"

namespace cuv {

template <typename Derived>
void check_finite(const Eigen::DenseBase<Derived>& x, const std::string& what) {
  if (!x.allFinite()) throw SolverError(what + " contains non-finite values");
}

inline void check_finite(const Eigen::SparseMatrix<double>& A, const std::string& what) {
  for (Eigen::Index i = 0; i < A.nonZeros(); ++i)
    if (!std::isfinite(A.valuePtr()[i])) throw SolverError(what + " contains non-finite values");
}

}  // namespace cuv
