#pragma once
// The machinery the untangling and the refinement share: each face's
// gradient operator and Jacobian, and a symmetric matrix over
// x = [u (n); v (n); alpha (scales)] whose pattern (face blocks, C^T C,
// diagonal) is built once and refilled in place every iteration.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/edge_rows.h"
#include "cuv/local_frames.h"
#include "cuv/types.h"

namespace cuv {

struct FaceGeometry {
  std::array<int, 3> v;           // island vertex per corner
  Eigen::Matrix<double, 2, 3> G;  // gradient operator in the face's frame
  double area;                    // 3D area
};
std::vector<FaceGeometry> face_geometry(const TriMesh& mesh, const LocalFrames& frames);

// The face's unknowns in x: u0 u1 u2 v0 v1 v2 (n island vertices).
std::array<int, 6> face_dofs(const FaceGeometry& d, int n);

// J = (G X)^T: rows u, v; columns the frame's x, y.
Eigen::Matrix2d face_jacobian(const FaceGeometry& d, const MatX2d& uv);

// Faces whose signed UV area (corner order) is <= 0.
int inverted_faces(const std::vector<FaceGeometry>& faces, const MatX2d& uv);

// The lower triangle of a symmetric matrix over [u (n); v (n); alpha (scales)]
// with a fixed pattern: face blocks (dofs u0 u1 u2 v0 v1 v2), C^T C, diagonal.
class FaceSystem {
 public:
  FaceSystem(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows);
  void zero();
  void add_face(int f, const Eigen::Matrix<double, 6, 6>& H);
  void add_diagonal(double value);
  void add_diagonal(int i, double value);
  void add_CtC(double rho);
  double max_diagonal() const;
  const Eigen::SparseMatrix<double>& matrix() const { return M_; }
  int size() const { return static_cast<int>(M_.rows()); }

 private:
  std::vector<int> build_pattern(const std::vector<int>& row, const std::vector<int>& col, int size);

  Eigen::SparseMatrix<double> M_;
  std::vector<std::array<int, 21>> face_index_;
  std::vector<int> diagonal_index_;
  std::vector<int> ctc_index_;
  std::vector<double> ctc_value_;
};

}  // namespace cuv
