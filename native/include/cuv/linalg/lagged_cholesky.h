#pragma once
// Solving a run of slowly changing symmetric positive definite matrices (a
// Newton iteration's Hessians, one pattern) without factorising each: a
// matrix is solved by conjugate gradients (Eigen's) preconditioned with the
// CHOLMOD factorisation of an earlier one, and factorised afresh when CG
// does not reach the tolerance within max_cg iterations, when the factor
// has served max_lag matrices since its own, or after a solve that took CG
// more than refresh_after iterations. A step of the untangling then costs
// a few solves with L instead of a factorisation (man's two largest repair
// patches, 4.2k and 5.1k unknowns: 2.4 ms a factorisation, 0.1 ms a solve).
//
// The solutions are inexact (relative residual below `tolerance`), which a
// Newton step with a line search tolerates: CG from zero on a positive
// definite system gives a descent direction at every iteration.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/linalg/sparse_cholesky.h"

namespace cuv {

class LaggedCholesky {
 public:
  struct Settings {
    int max_lag = 0;         // matrices one factorisation may precondition (0: factorise each)
    double tolerance = 0.5;  // CG's relative residual |b - A x| / |b|
    int max_cg = 20;         // CG iterations before the matrix is factorised after all
    int refresh_after = 8;   // CG iterations past which the next matrix is factorised
    // Matrices of fewer rows are all factorised: there a factorisation
    // costs only a few solves, and the rougher steps cost more than it.
    int min_rows = 0;
  };

  LaggedCholesky(std::string what, Settings settings);

  // The next matrix, its lower triangle (the same pattern every time; it
  // must outlive the solves). Factorises it now unless the last factor may
  // serve it; false when that factorisation finds it not positive definite.
  bool set_matrix(const Eigen::SparseMatrix<double>& lower);
  // x ~ A^-1 b for the current matrix; false when the factorisation it
  // needed after all found the matrix not positive definite.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

  // Whether it has taken matrices of exactly this pattern (compressed), so
  // that it may go on with this one.
  bool serves(const Eigen::SparseMatrix<double>& lower) const;

  // The next matrix is factorised, whatever the lag: a run of another
  // energy's matrices on the same pattern, which keeps the analysis.
  void refresh() { lag_ = settings_.max_lag; }

  int factorizations() const { return factorizations_; }
  int cg_iterations() const { return cg_iterations_; }

 private:
  bool factorize_current();

  SparseCholesky factor_;
  Settings settings_;
  const Eigen::SparseMatrix<double>* matrix_ = nullptr;  // the current one
  std::vector<int> outer_, inner_;  // the pattern every matrix shares (the first one's)
  bool factorized_ = false;  // some matrix has been factorised
  bool current_ = false;     // the factor is the current matrix's own
  int lag_ = 0;              // matrices served since the factor's own
  int factorizations_ = 0, cg_iterations_ = 0;
};

}  // namespace cuv
