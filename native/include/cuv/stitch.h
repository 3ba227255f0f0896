#pragma once
// Step 2 (paper §4.2): the planar mesh whose per-triangle Jacobians are as
// close as possible to the step-1 rotations,
//   min 1/2 sum_t w_t sum_(i,j) cot(theta_t^k) |(u_j - u_i) - R_t (x_j - x_i)|^2,
// i.e. L u = b for both UV coordinates, L the weighted cotangent Laplacian.
// Vertex 0 is fixed at the origin (translation gauge).

#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/local_frames.h"
#include "cuv/types.h"

namespace cuv {

class Stitcher {
 public:
  // theta: per-face frame rotation from step 1. Keeps the CHOLMOD analysis
  // across solve() calls.
  Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta);

  // UV per vertex for the given per-face weights (one per face, > 0).
  MatX2d solve(const std::vector<double>& face_weight);

 private:
  const TriMesh& mesh_;
  const LocalFrames& frames_;
  std::vector<double> theta_;
  std::vector<std::array<double, 3>> cot_;  // cot of the angle opposite halfedge k
  SparseCholesky cholesky_;
};

}  // namespace cuv
