#include "geometry_checks.h"

#include <complex>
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

namespace cuv_test {

Eigen::MatrixXd vertex_uv(const cuv::MeshInput& in, const cuv::Result& r) {
  Eigen::MatrixXd uv = Eigen::MatrixXd::Zero(in.vertices.rows(), 2);
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) uv.row(in.triangles(t, k)) = corner_uv(r, t, k).transpose();
  return uv;
}

double line_residual(const Eigen::MatrixXd& uv, const std::vector<int>& chain) {
  Eigen::MatrixXd P(chain.size(), 2);
  for (size_t k = 0; k < chain.size(); ++k) P.row(k) = uv.row(chain[k]);
  const Eigen::RowVector2d c = P.colwise().mean();
  P.rowwise() -= c;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeThinV);
  double length = 0;
  for (size_t k = 1; k < chain.size(); ++k) length += (uv.row(chain[k]) - uv.row(chain[k - 1])).norm();
  return (P * svd.matrixV().col(1)).cwiseAbs().maxCoeff() / length;
}

double circle_residual(const Eigen::MatrixXd& uv, const std::vector<int>& chain) {
  // circle through three well-spread points, then every point's distance
  const int n = static_cast<int>(chain.size());
  const Eigen::Vector2d a = uv.row(chain[0]), b = uv.row(chain[n / 3]), c = uv.row(chain[2 * n / 3]);
  Eigen::Matrix2d A;
  A << 2 * (b - a).transpose(), 2 * (c - a).transpose();
  const Eigen::Vector2d rhs(b.squaredNorm() - a.squaredNorm(), c.squaredNorm() - a.squaredNorm());
  const Eigen::Vector2d centre = A.partialPivLu().solve(rhs);
  const double radius = (a - centre).norm();
  double worst = 0;
  for (int v : chain) worst = std::max(worst, std::abs((Eigen::Vector2d(uv.row(v)) - centre).norm() - radius));
  return worst / radius;
}

double uv_angle(const Eigen::MatrixXd& uv, int a, int b, int c, int d) {
  const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(d) - uv.row(c);
  return std::atan2(e1.x() * e2.y() - e1.y() * e2.x(), e1.dot(e2));
}

}  // namespace cuv_test

namespace cuv_test {

double similarity_residual(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& points) {
  using C = std::complex<double>;
  const Eigen::RowVector2d cr = reference.colwise().mean(), cp = points.colwise().mean();
  auto at = [](const Eigen::MatrixXd& m, const Eigen::RowVector2d& c, int k) {
    return C(m(k, 0) - c.x(), m(k, 1) - c.y());
  };
  const int n = static_cast<int>(points.rows());
  C num, den;  // complex least squares: points ~ z reference
  for (int k = 0; k < n; ++k) {
    num += std::conj(at(reference, cr, k)) * at(points, cp, k);
    den += std::norm(at(reference, cr, k));
  }
  const C z = num / den;
  double worst = 0, diameter = 0;
  for (int k = 0; k < n; ++k) {
    worst = std::max(worst, std::abs(at(points, cp, k) - z * at(reference, cr, k)));
    for (int j = 0; j < k; ++j) diameter = std::max(diameter, (points.row(k) - points.row(j)).norm());
  }
  return worst / diameter;
}

double shape_residual(const cuv::MeshInput& in, const Eigen::MatrixXd& uv, const std::vector<int>& chain) {
  const int n = static_cast<int>(chain.size());
  Eigen::MatrixXd X(n, 3), P(n, 2);
  for (int k = 0; k < n; ++k) {
    X.row(k) = in.vertices.row(chain[k]);
    P.row(k) = uv.row(chain[k]);
  }
  X.rowwise() -= X.colwise().mean().eval();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinV);
  Eigen::MatrixXd plane = X * svd.matrixV().leftCols(2);  // plane coordinates
  const double as_is = similarity_residual(plane, P);
  plane.col(1) *= -1;  // the plane seen from its other side
  return std::min(as_is, similarity_residual(plane, P));
}

double region_residual(const cuv::MeshInput& in, const cuv::Result& r, const std::vector<int>& faces) {
  std::vector<double> ratio;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const double l2 = (corner_uv(r, f, (k + 1) % 3) - corner_uv(r, f, k)).norm();
      const double l3 = (in.vertices.row(in.triangles(f, (k + 1) % 3)) - in.vertices.row(in.triangles(f, k))).norm();
      ratio.push_back(l2 / l3);
    }
  double mean = 0, worst = 0;
  for (double x : ratio) mean += x / double(ratio.size());
  for (double x : ratio) worst = std::max(worst, std::abs(x / mean - 1));
  return worst;
}

std::vector<int> boundary_loop(const cuv::MeshInput& in, int start) {
  std::map<std::pair<int, int>, int> count;
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) ++count[std::minmax(in.triangles(t, k), in.triangles(t, (k + 1) % 3))];
  std::map<int, int> next;  // boundary edges in the faces' direction
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = in.triangles(t, k), b = in.triangles(t, (k + 1) % 3);
      if (count[std::minmax(a, b)] == 1) next[a] = b;
    }
  std::vector<int> loop{start};
  for (int v = next.at(start); v != start; v = next.at(v)) loop.push_back(v);
  return loop;
}

}  // namespace cuv_test
