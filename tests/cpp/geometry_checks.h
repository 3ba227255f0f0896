#pragma once
// Figures computed from the UVs of a result alone (never the solver's report).

#include <vector>

#include <Eigen/Core>

#include "cuv/result.h"
#include "cuv/unwrap.h"

namespace cuv_test {

inline Eigen::Vector2d corner_uv(const cuv::Result& r, int t, int k) {
  return r.uv.row(3 * t + k).transpose();
}

inline double signed_area(const cuv::Result& r, int t) {
  const Eigen::Vector2d a = corner_uv(r, t, 0), b = corner_uv(r, t, 1), c = corner_uv(r, t, 2);
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

inline int count_flipped(const cuv::Result& r) {
  int n = 0;
  for (int t = 0; t < r.uv.rows() / 3; ++t) n += signed_area(r, t) <= 0;
  return n;
}

// Largest |UV length / 3D length - 1| over every triangle edge.
inline double max_edge_length_error(const cuv::MeshInput& in, const cuv::Result& r) {
  double worst = 0;
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i = in.triangles(t, k), j = in.triangles(t, (k + 1) % 3);
      const double l3 = (in.vertices.row(j) - in.vertices.row(i)).norm();
      const double l2 = (corner_uv(r, t, (k + 1) % 3) - corner_uv(r, t, k)).norm();
      worst = std::max(worst, std::abs(l2 / l3 - 1));
    }
  return worst;
}

// Largest UV distance between the two corners of one vertex across an edge
// shared by two triangles; with `seam_edges` true, over seam edges only
// (then it should be large), else over the non-seam edges (should be 0).
double max_corner_gap(const cuv::MeshInput& in, const cuv::Result& r, bool seam_edges);

// For a planar mesh (one island): the largest vertex distance between the
// UVs and the mesh's own plane coordinates (oriented by its faces) after the
// best rigid motion; a mirror image counts as a failure.
double rigid_fit_error(const cuv::MeshInput& planar, const cuv::Result& r);

}  // namespace cuv_test

namespace cuv_test {

// UV of each vertex, for a result without seams (every corner agrees).
Eigen::MatrixXd vertex_uv(const cuv::MeshInput& in, const cuv::Result& r);

// Residuals of chains of vertex UVs, relative to the chain's size.
double line_residual(const Eigen::MatrixXd& uv, const std::vector<int>& chain);
double circle_residual(const Eigen::MatrixXd& uv, const std::vector<int>& chain);
// Angle (radians, counter-clockwise) from UV edge a->b to UV edge c->d.
double uv_angle(const Eigen::MatrixXd& uv, int a, int b, int c, int d);

}  // namespace cuv_test

namespace cuv_test {

// The best similarity (no mirror) from 2D `reference` onto `points`, row
// for row: its largest miss, relative to the points' diameter.
double similarity_residual(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& points);

// Largest distance between the UV chain and the chain's 3D points projected
// on their best-fit plane, after the best similarity (either orientation of
// the plane), relative to the UV chain's diameter.
double shape_residual(const cuv::MeshInput& in, const Eigen::MatrixXd& uv, const std::vector<int>& chain);

// For a set of triangles: largest |UV length / (s 3D length) - 1| over their
// edges, s the mean ratio (0 for a rigid copy up to scale).
double region_residual(const cuv::MeshInput& in, const cuv::Result& r, const std::vector<int>& faces);

// The boundary loop through vertex `start`, in the faces' direction.
std::vector<int> boundary_loop(const cuv::MeshInput& in, int start);

}  // namespace cuv_test
