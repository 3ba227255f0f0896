#pragma once
// The solver's stages up to step 1 on island 0 of a mesh, for the tests that
// drive step 2, re-weighting and the flip-free stages themselves.

#include <vector>

#include "cuv/islands.h"
#include "cuv/lower_constraints.h"
#include "cuv/solve_island.h"
#include "cuv/unwrap.h"

namespace cuv_test {

struct SteppedIsland {
  std::vector<cuv::Island> islands;
  std::vector<cuv::PreparedIsland> prepared;
  std::vector<cuv::IslandConstraints> lowered;
  std::vector<double> theta;  // island 0's face rotations from step 1
};

// Cut, prepare and lower every island; step 1 on island 0.
SteppedIsland step1(const cuv::MeshInput& in);

}  // namespace cuv_test
