#pragma once
// Checks the raw input before anything is built from it. Every failure is an
// InputError naming the offending vertex, face, edge or seam by index.

#include "cuv/edge_table.h"
#include "cuv/islands.h"
#include "cuv/local_frames.h"
#include "cuv/unwrap.h"

namespace cuv {

// Finite coordinates, indices in range, no face repeating a vertex, no
// zero-area face, every edge in at most two faces with opposite directions,
// every seam a mesh edge. Returns the mesh's edge table for the seam
// cutting to reuse.
EdgeTable validate_input(const MeshInput& input);

// The same zero-area test on an island's frames, which the solver builds
// from coordinates relative to the island's extent: a face validate_input()
// passed can lose its area there when it is smaller than double precision
// resolves across the island (fuzzing: a face 0.06 across in an island
// 1e13 across came out with collinear corners and a NaN distortion).
// `extent`: the island's bounding-box diagonal in input units.
void check_island_areas(const Island& island, const LocalFrames& frames, double extent);

}  // namespace cuv
