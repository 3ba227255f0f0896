#include "cuv/fan_walk.h"

namespace cuv {

int corner_index(const TriMesh& mesh, TriMesh::HalfedgeHandle h) {
  const auto f = mesh.face_handle(h);
  for (int k = 0; k < 3; ++k)
    if (face_halfedge(mesh, f, k) == h) return k;
  return -1;
}

ArcWalk walk_arc(const TriMesh& mesh, const LocalFrames& frames, TriMesh::HalfedgeHandle from,
                 TriMesh::HalfedgeHandle to) {
  ArcWalk walk;
  if (mesh.is_boundary(from)) return walk;  // no face to start in
  walk.first_face = mesh.face_handle(from);
  TriMesh::HalfedgeHandle h = from;
  while (true) {
    walk.angle_sum += frames.angle[mesh.face_handle(h).idx()][corner_index(mesh, h)];
    ++walk.faces;
    const auto x = mesh.prev_halfedge_handle(h);  // the edge to cross next
    const auto next = mesh.opposite_halfedge_handle(x);
    if (next == to) {  // the edge of `to` bounds the arc: not crossed
      walk.complete = true;
      return walk;
    }
    if (!to.is_valid() && next == from) {  // a full turn crosses back into the first face
      walk.crossed.push_back(x);
      walk.complete = true;
      return walk;
    }
    if (mesh.is_boundary(next) || next == from) return walk;
    walk.crossed.push_back(x);
    h = next;
  }
}

}  // namespace cuv
