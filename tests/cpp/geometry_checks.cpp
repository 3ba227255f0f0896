#include "geometry_checks.h"

#include <map>
#include <set>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace cuv_test {

double max_corner_gap(const cuv::MeshInput& in, const cuv::Result& r, bool seam_edges) {
  std::set<std::pair<int, int>> seams;
  for (int s = 0; s < in.seams.rows(); ++s)
    seams.insert(std::minmax(in.seams(s, 0), in.seams(s, 1)));
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> uses;  // edge -> (triangle, k)
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      uses[std::minmax(in.triangles(t, k), in.triangles(t, (k + 1) % 3))].push_back({t, k});
  double worst = 0;
  for (const auto& [edge, list] : uses) {
    if (list.size() != 2 || seams.count(edge) != (seam_edges ? 1u : 0u)) continue;
    for (int v : {edge.first, edge.second}) {
      Eigen::Vector2d p[2];
      for (int s = 0; s < 2; ++s) {
        const auto [t, k] = list[s];
        for (int c = 0; c < 3; ++c)
          if (in.triangles(t, c) == v) p[s] = corner_uv(r, t, c);
      }
      worst = std::max(worst, (p[0] - p[1]).norm());
    }
  }
  return worst;
}

double rigid_fit_error(const cuv::MeshInput& in, const cuv::Result& r) {
  const Eigen::Vector3d a = in.vertices.row(in.triangles(0, 0)), b = in.vertices.row(in.triangles(0, 1)),
                        c = in.vertices.row(in.triangles(0, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized(), e1 = (b - a).normalized(),
                        e2 = n.cross(e1);
  Eigen::MatrixXd planar_xy(in.vertices.rows(), 2);
  for (int i = 0; i < in.vertices.rows(); ++i) {
    const Eigen::Vector3d p = in.vertices.row(i).transpose() - a;
    planar_xy.row(i) << p.dot(e1), p.dot(e2);
  }
  // one UV per vertex (single island, so corners agree)
  Eigen::MatrixXd uv(planar_xy.rows(), 2);
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) uv.row(in.triangles(t, k)) = corner_uv(r, t, k).transpose();
  const Eigen::RowVector2d cp = planar_xy.colwise().mean(), cq = uv.colwise().mean();
  const Eigen::MatrixXd P = planar_xy.rowwise() - cp, Q = uv.rowwise() - cq;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(P.transpose() * Q, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d R = svd.matrixV() * svd.matrixU().transpose();
  if (R.determinant() < 0) return 1e300;  // a mirror image is not a rigid motion
  return ((P * R.transpose()) - Q).rowwise().norm().maxCoeff();
}

}  // namespace cuv_test
