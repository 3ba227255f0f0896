#pragma once
// Step 2 (paper §4.2): the planar mesh whose per-triangle Jacobians are as
// close as possible to the step-1 rotations,
//   min 1/2 sum_t w_t sum_(i,j) cot(theta_t^k) |(u_j - u_i) - R_t (x_j - x_i)|^2
//       + sum_g W_g (alpha_g - 1)^2
//   subject to  u_j - u_i = alpha_g R_t (x_j - x_i) on every constrained edge,
//               u_p = pin_p.
// Without constraint rows that is L u = b for both coordinates (L the
// weighted cotangent Laplacian). With them the KKT system is solved by the
// augmented Lagrangian: (H + rho C^T C) x = f + C^T (rho d - lambda), with
// the factorisation kept, until C x = d to round-off. Without pins vertex 0
// is fixed at the origin (translation gauge).

#include <array>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"
#include "cuv/types.h"

namespace cuv {

struct StitchResult {
  MatX2d uv;              // per island vertex
  Eigen::VectorXd alpha;  // per scale unknown
};

class Stitcher {
 public:
  // theta: per-face frame rotation from step 1. `constraints` may be null;
  // its pins are used only if use_pins. Keeps the CHOLMOD analysis across
  // solve() calls.
  Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta,
           const IslandConstraints* constraints, bool use_pins);

  // face_weight: one per face (> 0); scale_weight: one per scale unknown.
  StitchResult solve(const std::vector<double>& face_weight, const std::vector<double>& scale_weight);

  int scale_unknowns() const { return n_alpha_; }

 private:
  void build_constraint_rows(const IslandConstraints& constraints);
  void assemble_laplacian(const std::vector<double>& face_weight, int blocks,
                          std::vector<Eigen::Triplet<double>>& triplets, Eigen::MatrixXd& rhs) const;
  StitchResult expand(const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd alpha) const;

  const TriMesh& mesh_;
  const LocalFrames& frames_;
  std::vector<double> theta_;
  std::vector<int> free_index_;             // vertex -> unknown, -1 if fixed
  MatX2d fixed_uv_;                         // value of each fixed vertex
  int n_free_ = 0, n_alpha_ = 0;
  Eigen::SparseMatrix<double> C_;           // rows over [u_free, v_free, alpha]
  Eigen::VectorXd d_;
  std::vector<int> row_owner_;
  SparseCholesky cholesky_;
};

}  // namespace cuv
