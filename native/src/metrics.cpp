#include "cuv/metrics.h"

#include <cmath>

#include <Eigen/LU>

namespace cuv {

double signed_uv_area(const TriMesh& mesh, const MatX2d& uv, TriMesh::FaceHandle f) {
  auto fv = mesh.cfv_iter(f);
  const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
  const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(c) - uv.row(a);
  return 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
}

std::vector<int> flipped_faces(const TriMesh& mesh, const MatX2d& uv) {
  std::vector<int> flipped;
  for (auto f : mesh.faces())
    if (!(signed_uv_area(mesh, uv, f) > 0)) flipped.push_back(f.idx());
  return flipped;
}

FaceDistortion face_distortion(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv) {
  double area3d = 0, area2d = 0;
  for (auto f : mesh.faces()) {
    area3d += frames.area[f.idx()];
    area2d += std::abs(signed_uv_area(mesh, uv, f));
  }
  const double scale = area2d > 0 ? std::sqrt(area3d / area2d) : 1.0;
  FaceDistortion d;
  d.sigma_max.resize(mesh.n_faces());
  d.sigma_min.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    const auto& c = frames.corner[f.idx()];
    Eigen::Matrix2d P, Q;
    P << c[1] - c[0], c[2] - c[0];
    std::array<int, 3> v{};
    for (int k = 0; k < 3; ++k) v[k] = mesh.from_vertex_handle(face_halfedge(mesh, f, k)).idx();
    Q.col(0) = (uv.row(v[1]) - uv.row(v[0])).transpose() * scale;
    Q.col(1) = (uv.row(v[2]) - uv.row(v[0])).transpose() * scale;
    const Eigen::Matrix2d J = Q * P.inverse();
    // closed-form singular values of a 2x2 matrix
    const double e = (J(0, 0) + J(1, 1)) / 2, g = (J(0, 0) - J(1, 1)) / 2;
    const double h = (J(1, 0) + J(0, 1)) / 2, k = (J(1, 0) - J(0, 1)) / 2;
    const double q = std::hypot(e, k), r = std::hypot(g, h);
    d.sigma_max[f.idx()] = q + r;
    d.sigma_min[f.idx()] = std::abs(q - r);
  }
  return d;
}

std::vector<int> collapsed_faces(const FaceDistortion& d) {
  std::vector<int> collapsed;
  for (size_t f = 0; f < d.sigma_max.size(); ++f)
    if (d.sigma_max[f] * d.sigma_min[f] < kCollapsed) collapsed.push_back(static_cast<int>(f));
  return collapsed;
}

std::vector<int> collapsed_faces(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv) {
  return collapsed_faces(face_distortion(mesh, frames, uv));
}

DistortionSums distortion_sums(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv) {
  return distortion_sums(frames, face_distortion(mesh, frames, uv));
}

DistortionSums distortion_sums(const LocalFrames& frames, const FaceDistortion& d) {
  DistortionSums s;
  for (size_t f = 0; f < d.sigma_max.size(); ++f) {
    const double a = frames.area[f], s1 = d.sigma_max[f], s2 = d.sigma_min[f];
    s.area += a;
    s.conformal += a * (s2 > 0 ? s1 / s2 : 1e300);
    s.isometric += a * ((s1 - 1) * (s1 - 1) + (s2 - 1) * (s2 - 1));
  }
  return s;
}

Distortion DistortionSums::mean() const {
  Distortion d;
  if (area > 0) {
    d.conformal = std::min(conformal / area, 1e300);
    d.isometric = isometric / area;
  }
  return d;
}

}  // namespace cuv
