#pragma once
// A flip-free starting map for the refinement (Tutte 1963, Floater 1997):
// the outer boundary on a circle by arc length, every other vertex the
// average of its neighbours. Holes are first filled by a virtual vertex
// joined to the hole's loop, so the mesh is a disk and the map stays
// injective.

#include "cuv/homology.h"
#include "cuv/types.h"

namespace cuv {

// UV per island vertex, in a unit disk.
MatX2d tutte_embedding(const TriMesh& mesh, const Topology& topology);

}  // namespace cuv
