#pragma once
// Boundary loops and topology of an island: which loop is the outer one,
// which are holes, and whether the island is a planar domain at all.

#include <vector>

#include "cuv/islands.h"

namespace cuv {

struct Topology {
  // Each loop as its boundary halfedges in order (faceless side on the left).
  std::vector<std::vector<TriMesh::HalfedgeHandle>> loops;
  int outer_loop = -1;  // index into loops: the longest one in 3D
  int euler_characteristic = 0;
  int genus = 0;
};

// Throws InputError for an island without boundary or with handles: neither
// has a flat embedding, the artist must add seams.
Topology analyse_topology(const Island& island);

}  // namespace cuv
