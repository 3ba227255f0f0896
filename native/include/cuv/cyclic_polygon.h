#pragma once
// The exact cyclic polygon with given side lengths (Pinelis 2005): the one
// polygon whose vertices lie on a circle. The paper's length-proportional
// sector angles only approximate it and would not close in step 2.

#include <vector>

namespace cuv {

// Interior angle at vertex i, between side i-1 and side i (side i joins
// vertex i to vertex i+1, cyclically). Throws InputError if no polygon has
// these sides (the longest is not shorter than the sum of the others).
std::vector<double> cyclic_polygon_angles(const std::vector<double>& sides);

}  // namespace cuv
