#pragma once
// The library's entry point: the paper's two-step method on every island.

#include <vector>

#include "cuv/constraints.h"
#include "cuv/options.h"
#include "cuv/result.h"
#include "cuv/types.h"

namespace cuv {

struct MeshInput {
  MatX3d vertices;   // n x 3
  MatX3i triangles;  // m x 3, counter-clockwise seen from outside
  MatX2i seams;      // k x 2 vertex pairs; each must be a mesh edge
  std::vector<Constraint> constraints;
};

// Throws InputError (bad mesh, seams, malformed or conflicting constraints,
// naming them by index) or SolverError (numerics). The result never
// contains NaN.
Result unwrap(const MeshInput& input, const Options& options = {});

}  // namespace cuv
