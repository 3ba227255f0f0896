#include <array>
#include <vector>

#include "cuv/homology.h"
#include "cuv/parallel.h"
#include "cuv/solve_island.h"
#include "cuv/validate.h"

namespace cuv {
namespace {

// Moves the points to their centre and scales them to a unit bounding-box
// diagonal; returns the scale to multiply the UVs by.
double normalise(std::vector<OpenMesh::Vec3d>& points) {
  OpenMesh::Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const OpenMesh::Vec3d& p : points) {
    lo.minimize(p);
    hi.maximize(p);
  }
  const OpenMesh::Vec3d centre = (lo + hi) / 2;
  const double diagonal = (hi - lo).norm();
  for (OpenMesh::Vec3d& p : points) p = (p - centre) / diagonal;
  return diagonal;
}

std::vector<OpenMesh::Vec3d> points_of(const TriMesh& mesh) {
  std::vector<OpenMesh::Vec3d> points;
  points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) points.push_back(mesh.point(v));
  return points;
}

}  // namespace

PreparedIsland prepare_island(Island& island) {
  PreparedIsland p;
  p.topology = analyse_topology(island);
  std::vector<OpenMesh::Vec3d> points = points_of(island.mesh);
  p.scale = normalise(points);
  for (auto v : island.mesh.vertices()) island.mesh.set_point(v, points[v.idx()]);
  p.frames = compute_local_frames(island.mesh);
  check_island_areas(island, p.frames, p.scale);
  return p;
}

PreparedIsland build_and_prepare_island(Island& island, const MatX3d& vertices, int threads) {
  PreparedIsland p;
  std::vector<OpenMesh::Vec3d> points = island_points(island, vertices);
  p.scale = normalise(points);
  const size_t m = island.triangles.size();
  resize_face_frames(p.frames, m);
  // add_face(a, b, c) starts the face at its halfedge c -> a (OpenMesh 9):
  // corner k of the frame is face corner k + 2.
  auto face_frames = [&] {
    for (size_t f = 0; f < m; ++f) {
      const auto& cv = island.corner_vertex[f];
      set_face_frame(p.frames, f, {points[cv[2]], points[cv[0]], points[cv[1]]});
    }
  };
  auto mesh = [&] { build_island_mesh(island, points); };
  if (threads >= 2 && m >= kFramesBesideFaces) {
    parallel_for({0, 1}, 2, [&](int job) { job == 0 ? mesh() : face_frames(); });
  } else {
    mesh();
    face_frames();
  }
  // An OpenMesh that starts its faces elsewhere gets those faces' frames again.
  const TriMesh& built = island.mesh;
  for (auto f : built.faces())
    if (built.from_vertex_handle(built.halfedge_handle(f)).idx() != island.corner_vertex[f.idx()][2])
      set_face_frame(p.frames, f.idx(), face_corner_points(built, f));
  set_halfedge_frames(built, p.frames);
  p.topology = analyse_topology(island);
  check_island_areas(island, p.frames, p.scale);
  return p;
}

}  // namespace cuv
