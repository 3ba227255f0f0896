#pragma once
// Each constraint measured on the output UVs (never on the solver's own
// figures), as ../shared/tools/uvcheck.py would:
//   line   - largest distance from the best-fit line / chain length
//            (and for an axis, the direction's angle to it, radians)
//   circle - largest |distance to the fitted centre - radius| / radius
//   shape  - largest distance after the best similarity from the outline
//            the lowering keeps (shape_outline.h; a closed one or its
//            mirror image), / the chain's UV diameter
//   region - largest |UV length / (s * 3D length) - 1| over its edges, s the mean ratio
//   angle  - |measured - wanted| in radians
//   pin    - UV distance from the pin
// Chains along a seam are measured on every side.

#include <vector>

#include "cuv/islands.h"
#include "cuv/result.h"

namespace cuv {

// uv[i]: per island vertex of islands[i], in the output's units.
std::vector<ConstraintReport> measure_constraints(const MeshInput& input,
                                                  const std::vector<Island>& islands,
                                                  const std::vector<MatX2d>& uv);

}  // namespace cuv
