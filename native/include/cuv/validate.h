#pragma once
// Checks the raw input before anything is built from it. Every failure is an
// InputError naming the offending vertex, face, edge or seam by index.

#include "cuv/edge_table.h"
#include "cuv/unwrap.h"

namespace cuv {

// Finite coordinates, indices in range, no face repeating a vertex, no
// zero-area face, every edge in at most two faces with opposite directions,
// every seam a mesh edge. Returns the mesh's edge table for the seam
// cutting to reuse.
EdgeTable validate_input(const MeshInput& input);

}  // namespace cuv
