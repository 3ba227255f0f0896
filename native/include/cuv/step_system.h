#pragma once
// A step's system without the unknowns that a row holds alone (a patch's
// fixed vertices, pinned where they are: local_repair.cpp). A step of the
// untangling or the refinement from a map that satisfies the rows leaves
// them at 0, so they need not be factorised with the rest: the repair's
// patches, 3-23% of their unknowns; CLI over the 8 benchmark meshes of 15k
// faces or more, plain and constrained, each also renumbered twice
// (tests/bench/ab.py, medians of 2): the untangling's repair 2.45 -> 2.18
// s, the same iterations, the same maps to the distortion's third digit.

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/linalg/lagged_cholesky.h"

namespace cuv {

// A step's system of 2000 unknowns or more solved with the factorisation of
// one or two steps back as CG's preconditioner (lagged_cholesky.h), to half
// its residual, else factorised: rougher steps, fewer factorisations. On
// smaller patches the rougher steps cost more than the factorisations they
// save. The untangling's Newton steps, CLI, tests/bench/ab.py over the 8
// benchmark meshes of 15k faces or more, plain and constrained, each also
// renumbered twice, medians of 2: repair 2.00 -> 1.73 s, the solves 7.25
// -> 7.01 s (man 0.160 -> 0.136 s, bunny00 0.155 -> 0.142 s; armadillo
// 0.168 -> 0.176 s), the same flips (none), isometric distortion within
// 0.005. At a lag of 4 without the refresh, armadillo took 9-12% longer
// instead. The refinement's SLIM steps on the repair's patches the same,
// with the untangling's analysis (ab.py as above, 3 shuffles, the add-on's
// cases too, 80 in all, medians of 2): repair 5.41 -> 4.85 s, the solves
// 20.67 -> 20.22 s, no flips, isometric distortion 0.002 lower on average
// (at most 0.002 higher).
constexpr LaggedCholesky::Settings kStepSolves{2, 0.5, 20, 8, 2000};

class StepSystem {
 public:
  // pattern: the FaceSystem's matrix over the rows' unknowns, compressed
  StepSystem(const EdgeRows& rows, const Eigen::SparseMatrix<double>& pattern);
  // the free unknowns' block's pattern (its values: the last solve's)
  const Eigen::SparseMatrix<double>& pattern() const { return M_; }
  // The step A dx = rhs over the free unknowns with C dx = 0 on the rows
  // that do not hold an unknown alone, by an augmented Lagrangian of
  // penalty rho (A: the system's matrix, to which rho C^T C is added where
  // such rows are; its free block solved by `solver`), loosely: the
  // caller's exact projection finishes it. dx: every unknown, the held
  // ones 0. False when the solver found the matrix not positive definite.
  bool solve(LaggedCholesky& solver, FaceSystem& system, const Eigen::VectorXd& rhs, double rho,
             Eigen::VectorXd& dx);

 private:
  bool empty() const { return dof_.empty(); }  // every unknown held: the step is 0
  // the free unknowns' block of the FaceSystem's matrix, filled as it is now
  const Eigen::SparseMatrix<double>& matrix(const Eigen::SparseMatrix<double>& full);
  Eigen::VectorXd restrict(const Eigen::VectorXd& v) const;  // the free unknowns' entries
  Eigen::VectorXd expand(const Eigen::VectorXd& v) const;    // and back, the held ones 0

  std::vector<int> index_, dof_, from_;
  Eigen::SparseMatrix<double> C_, M_;  // the other rows over the free unknowns; the free block
};

}  // namespace cuv
