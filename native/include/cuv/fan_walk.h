#pragma once
// Walking the faces around a vertex counter-clockwise: the building block of
// every step-1 row (vertex rows, hole rows, prescribed angles).

#include <vector>

#include "cuv/local_frames.h"

namespace cuv {

struct ArcWalk {
  double angle_sum = 0;                         // corner angles at the vertex in the arc
  std::vector<TriMesh::HalfedgeHandle> crossed;  // interior edges crossed, each from face(h)
  int faces = 0;
  TriMesh::FaceHandle first_face;
  bool complete = false;  // reached `to` (or went all the way round when `to` is invalid)
};

// Walks counter-clockwise around from_vertex(from), starting in face(from),
// and stops before crossing the edge of `to` (an outgoing halfedge of the
// same vertex), or before the boundary; with `to` invalid, after one full
// turn around an interior vertex (crossing every edge once).
ArcWalk walk_arc(const TriMesh& mesh, const LocalFrames& frames, TriMesh::HalfedgeHandle from,
                 TriMesh::HalfedgeHandle to);

}  // namespace cuv
