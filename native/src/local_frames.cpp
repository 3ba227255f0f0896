#include "cuv/local_frames.h"

#include <cmath>

namespace cuv {

TriMesh::HalfedgeHandle face_halfedge(const TriMesh& mesh, TriMesh::FaceHandle f, int k) {
  auto h = mesh.halfedge_handle(f);
  for (int i = 0; i < k; ++i) h = mesh.next_halfedge_handle(h);
  return h;
}

LocalFrames compute_local_frames(const TriMesh& mesh) {
  const size_t m = mesh.n_faces();
  LocalFrames frames;
  frames.corner.resize(m);
  frames.angle.resize(m);
  frames.cot.resize(m);
  frames.area.resize(m);
  frames.halfedge_angle.assign(mesh.n_halfedges(), 0.0);
  for (auto f : mesh.faces()) {
    std::array<TriMesh::HalfedgeHandle, 3> h;
    std::array<OpenMesh::Vec3d, 3> p;
    for (int k = 0; k < 3; ++k) {
      h[k] = face_halfedge(mesh, f, k);
      p[k] = mesh.point(mesh.from_vertex_handle(h[k]));
    }
    const OpenMesh::Vec3d e0 = p[1] - p[0], e2 = p[2] - p[0];
    const double l0 = e0.norm();
    const OpenMesh::Vec3d x = e0 / l0;
    const OpenMesh::Vec3d n = OpenMesh::cross(e0, e2);
    const OpenMesh::Vec3d y = OpenMesh::cross(n.normalized(), x);
    auto& c = frames.corner[f.idx()];
    c[0] = Eigen::Vector2d(0, 0);
    c[1] = Eigen::Vector2d(l0, 0);
    c[2] = Eigen::Vector2d(OpenMesh::dot(e2, x), OpenMesh::dot(e2, y));
    frames.area[f.idx()] = 0.5 * n.norm();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = c[(k + 1) % 3] - c[k], b = c[(k + 2) % 3] - c[k];
      // atan2 of cross and dot: accurate for needle triangles, unlike acos.
      frames.angle[f.idx()][k] = std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
      frames.halfedge_angle[h[k].idx()] = std::atan2(a.y(), a.x());
    }
    for (int k = 0; k < 3; ++k) {  // angle at corner k+2, opposite the edge k -> k+1
      const Eigen::Vector2d a = c[k] - c[(k + 2) % 3], b = c[(k + 1) % 3] - c[(k + 2) % 3];
      frames.cot[f.idx()][k] = a.dot(b) / std::abs(a.x() * b.y() - a.y() * b.x());
    }
  }
  return frames;
}

double unfolding_rotation(const TriMesh& mesh, const LocalFrames& frames,
                          TriMesh::HalfedgeHandle h) {
  // The shared edge i->j has direction phi_f(h) in f and phi_g(opp h) + pi in g;
  // g's frame turned by this angle sees it along the same line as f.
  const auto o = mesh.opposite_halfedge_handle(h);
  return frames.halfedge_angle[h.idx()] - frames.halfedge_angle[o.idx()] - M_PI;
}

}  // namespace cuv
