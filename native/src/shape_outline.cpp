#include "cuv/shape_outline.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace cuv {

std::vector<Eigen::Vector2d> shape_outline(const TriMesh& mesh, const ChainSide& side, bool closed) {
  const size_t n = side.halfedges.size() + (closed ? 0 : 1);
  std::vector<Eigen::Vector3d> p(n);
  for (size_t k = 0; k < n; ++k) {
    const auto h = side.halfedges[std::min(k, side.halfedges.size() - 1)];
    const auto q = mesh.point(k < side.halfedges.size() ? mesh.from_vertex_handle(h) : mesh.to_vertex_handle(h));
    p[k] = Eigen::Vector3d(q[0], q[1], q[2]);
  }
  Eigen::MatrixXd X(n, 3);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& x : p) centre += x / double(n);
  for (size_t k = 0; k < n; ++k) X.row(k) = (p[k] - centre).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);  // thin V has 2 columns for 2 points
  const Eigen::Vector3d e1 = svd.matrixV().col(0);
  Eigen::Vector3d normal = svd.matrixV().col(2), surface = Eigen::Vector3d::Zero();
  for (auto h : side.halfedges)
    for (auto g : {h, mesh.opposite_halfedge_handle(h)})
      if (!mesh.is_boundary(g)) {
        const auto f = mesh.calc_face_normal(mesh.face_handle(g));
        surface += Eigen::Vector3d(f[0], f[1], f[2]);
      }
  if (normal.dot(surface) < 0) normal = -normal;
  const Eigen::Vector3d e2 = normal.cross(e1);
  std::vector<Eigen::Vector2d> out(n);
  for (size_t k = 0; k < n; ++k) out[k] = Eigen::Vector2d(p[k].dot(e1), p[k].dot(e2));
  return out;
}

std::vector<double> left_angles(const std::vector<Eigen::Vector2d>& q, bool closed) {
  const size_t n = q.size();
  std::vector<double> left(n, M_PI);
  for (size_t k = 0; k < n; ++k) {
    if (!closed && (k == 0 || k + 1 == n)) continue;
    const Eigen::Vector2d out = q[(k + 1) % n] - q[k], back = q[(k + n - 1) % n] - q[k];
    const double a = std::atan2(out.x() * back.y() - out.y() * back.x(), out.dot(back));
    left[k] = a < 0 ? a + 2 * M_PI : a;
  }
  return left;
}

int turning_number(const std::vector<double>& left) {
  double turn = 0;
  for (double a : left) turn += M_PI - a;
  return static_cast<int>(std::lround(turn / (2 * M_PI)));
}

}  // namespace cuv
