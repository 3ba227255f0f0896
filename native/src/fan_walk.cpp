#include "cuv/fan_walk.h"

namespace cuv {

ArcWalk walk_arc(const TriMesh& mesh, const LocalFrames& frames, TriMesh::HalfedgeHandle from,
                 TriMesh::HalfedgeHandle to) {
  ArcWalk walk;
  if (mesh.is_boundary(from)) return walk;  // no face to start in
  walk.first_face = mesh.face_handle(from);
  walk.crossed.reserve(8);  // a vertex's valence, mostly: no regrowth
  TriMesh::HalfedgeHandle h = from;
  while (true) {
    walk.angle_sum += frames.halfedge_corner_angle[h.idx()];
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
