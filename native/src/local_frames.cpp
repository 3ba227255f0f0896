#include "cuv/local_frames.h"

#include <algorithm>
#include <cmath>

namespace cuv {
namespace {

// Smallest angle (radians) that the cotangent weights see; cot(kMinWeightAngle)
// is about 1000. See robust_cotangents().
constexpr double kMinWeightAngle = 1e-3;

// Cotangent weights of a triangle with interior angles a[0..2] (summing to
// pi), cot[k] for the angle opposite the edge k -> k+1, i.e. at corner k+2.
//
// Why not the plain cotangents of a sliver: they are unbounded (a needle of
// height 1e-9 has a weight of 1e9 next to weights of 1) and CHOLMOD's pivots
// then lose every digit. Why not clamping each cotangent to [-1e3, 1e3]: a
// triangle's Dirichlet energy 1/2 sum_k c_k |u_{k+1} - u_k - t_k|^2 is
// positive semi-definite exactly when c0 c1 + c1 c2 + c2 c0 >= 0 and
// c0 + c1 + c2 >= 0. True cotangents satisfy c0 c1 + c1 c2 + c2 c0 = 1 for any
// triangle (angles summing to pi), but clamped ones do not: for angles
// (e, e, pi - 2e) they give 1e6 - 1e6 - 1e6 < 0, an indefinite term that makes
// the stitching matrix indefinite (CHOLMOD_NOT_POSDEF) or, worse, silently
// wrong.
//
// What we do instead: a triangle with an angle below kMinWeightAngle takes the
// cotangents of a slightly fatter triangle. The small angles are raised to
// kMinWeightAngle and the largest angle gives up what they gained, so the
// three angles still sum to pi: the identity above holds, the term stays PSD
// with a kernel of translations only, every weight is bounded by
// cot(kMinWeightAngle), and the minimiser of the term is still the
// triangle's own isometric layout (the weights are only the metric of the
// deviation; the targets t_k are untouched). Triangles whose angles are all
// above the threshold keep their exact cotangents (bit for bit as before), and
// the change is continuous at the threshold. The angles used by step 1
// (frames.angle) are never modified.
std::array<double, 3> robust_cotangents(const std::array<double, 3>& a,
                                        const std::array<Eigen::Vector2d, 3>& c) {
  std::array<double, 3> cot{};
  if (std::min({a[0], a[1], a[2]}) >= kMinWeightAngle) {
    for (int k = 0; k < 3; ++k) {  // angle at corner k+2, opposite the edge k -> k+1
      const Eigen::Vector2d u = c[k] - c[(k + 2) % 3], v = c[(k + 1) % 3] - c[(k + 2) % 3];
      cot[k] = u.dot(v) / std::abs(u.x() * v.y() - u.y() * v.x());
    }
    return cot;
  }
  int largest = 0;
  for (int j = 1; j < 3; ++j)
    if (a[j] > a[largest]) largest = j;
  std::array<double, 3> fat{};
  double others = 0;
  for (int j = 0; j < 3; ++j) {
    if (j == largest) continue;
    fat[j] = std::max(a[j], kMinWeightAngle);
    others += fat[j];
  }
  fat[largest] = M_PI - others;  // >= pi/3 - 2 kMinWeightAngle: still a valid angle
  for (int k = 0; k < 3; ++k) cot[k] = 1.0 / std::tan(fat[(k + 2) % 3]);
  return cot;
}

}  // namespace

TriMesh::HalfedgeHandle face_halfedge(const TriMesh& mesh, TriMesh::FaceHandle f, int k) {
  auto h = mesh.halfedge_handle(f);
  for (int i = 0; i < k; ++i) h = mesh.next_halfedge_handle(h);
  return h;
}

void resize_face_frames(LocalFrames& frames, size_t faces) {
  frames.corner.resize(faces);
  frames.angle.resize(faces);
  frames.cot.resize(faces);
  frames.area.resize(faces);
}

void set_face_frame(LocalFrames& frames, size_t f, const std::array<OpenMesh::Vec3d, 3>& p) {
  const OpenMesh::Vec3d e0 = p[1] - p[0], e2 = p[2] - p[0];
  const double l0 = e0.norm();
  const OpenMesh::Vec3d x = e0 / l0;
  const double twice_area = OpenMesh::cross(e0, e2).norm();
  auto& c = frames.corner[f];
  c[0] = Eigen::Vector2d(0, 0);
  c[1] = Eigen::Vector2d(l0, 0);
  // The height |e0 x e2| / |e0| is >= 0, so the frame is counter-clockwise by
  // construction; unlike a y-axis from the normalised normal, it stays
  // finite for a sliver whose normal has no direction.
  c[2] = Eigen::Vector2d(OpenMesh::dot(e2, x), twice_area / l0);
  frames.area[f] = 0.5 * twice_area;
  auto& angle = frames.angle[f];
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = c[(k + 1) % 3] - c[k], b = c[(k + 2) % 3] - c[k];
    // atan2 of cross and dot: accurate for needle triangles, unlike acos.
    angle[k] = std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
  }
  frames.cot[f] = robust_cotangents(angle, c);
}

void set_halfedge_frames(const TriMesh& mesh, LocalFrames& frames) {
  frames.halfedge_angle.assign(mesh.n_halfedges(), 0.0);
  frames.halfedge_corner_angle.assign(mesh.n_halfedges(), 0.0);
  for (auto f : mesh.faces()) {
    const auto& angle = frames.angle[f.idx()];
    std::array<TriMesh::HalfedgeHandle, 3> h;
    for (int k = 0; k < 3; ++k) {
      h[k] = face_halfedge(mesh, f, k);
      frames.halfedge_corner_angle[h[k].idx()] = angle[k];
    }
    // The halfedges' directions follow from the angles (halfedge 0 runs
    // along x, the frame is counter-clockwise): three atan2 fewer per face.
    frames.halfedge_angle[h[0].idx()] = 0.0;
    frames.halfedge_angle[h[1].idx()] = M_PI - angle[1];
    frames.halfedge_angle[h[2].idx()] = angle[0] - M_PI;
  }
}

std::array<OpenMesh::Vec3d, 3> face_corner_points(const TriMesh& mesh, TriMesh::FaceHandle f) {
  std::array<OpenMesh::Vec3d, 3> p;
  for (int k = 0; k < 3; ++k) p[k] = mesh.point(mesh.from_vertex_handle(face_halfedge(mesh, f, k)));
  return p;
}

LocalFrames compute_local_frames(const TriMesh& mesh) {
  LocalFrames frames;
  resize_face_frames(frames, mesh.n_faces());
  for (auto f : mesh.faces()) set_face_frame(frames, f.idx(), face_corner_points(mesh, f));
  set_halfedge_frames(mesh, frames);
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
