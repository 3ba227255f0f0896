#include "cuv/stitch.h"

#include <cmath>

namespace cuv {

Stitcher::Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta)
    : mesh_(mesh), frames_(frames), theta_(std::move(theta)), cholesky_("step 2") {
  cot_.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    const auto& c = frames.corner[f.idx()];
    for (int k = 0; k < 3; ++k) {
      // angle at corner k+2, opposite the edge k -> k+1
      const Eigen::Vector2d a = c[k] - c[(k + 2) % 3], b = c[(k + 1) % 3] - c[(k + 2) % 3];
      cot_[f.idx()][k] = a.dot(b) / std::abs(a.x() * b.y() - a.y() * b.x());
    }
  }
}

MatX2d Stitcher::solve(const std::vector<double>& face_weight) {
  const int n = static_cast<int>(mesh_.n_vertices());
  const int unknowns = n - 1;  // vertex 0 is fixed at the origin
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(12 * mesh_.n_faces());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 2);

  for (auto f : mesh_.faces()) {
    const auto& c = frames_.corner[f.idx()];
    const Eigen::Rotation2D<double> R(theta_[f.idx()]);
    for (int k = 0; k < 3; ++k) {
      const auto h = face_halfedge(mesh_, f, k);
      const int i = mesh_.from_vertex_handle(h).idx() - 1;
      const int j = mesh_.to_vertex_handle(h).idx() - 1;
      const double w = face_weight[f.idx()] * cot_[f.idx()][k];
      const Eigen::Vector2d target = R * (c[(k + 1) % 3] - c[k]);
      // 1/2 w |u_j - u_i - target|^2: normal equations on i and j
      if (i >= 0) {
        triplets.emplace_back(i, i, w);
        rhs.row(i) -= w * target.transpose();
      }
      if (j >= 0) {
        triplets.emplace_back(j, j, w);
        rhs.row(j) += w * target.transpose();
      }
      if (i >= 0 && j >= 0) {
        triplets.emplace_back(std::max(i, j), std::min(i, j), -w);
      }
    }
  }
  Eigen::SparseMatrix<double> L(unknowns, unknowns);
  L.setFromTriplets(triplets.begin(), triplets.end());
  cholesky_.factorize(L);
  const Eigen::MatrixXd x = cholesky_.solve(rhs);

  MatX2d uv(n, 2);
  uv.row(0).setZero();
  uv.bottomRows(unknowns) = x;
  return uv;
}

}  // namespace cuv
