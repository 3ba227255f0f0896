#pragma once
// Both steps and the re-weighting on one island, in a normalised frame
// (centroid at the origin, bounding-box diagonal 1) so that meshes at any
// scale behave like unit meshes; the UVs come back in the input's scale.

#include <map>
#include <string>
#include <vector>

#include "cuv/islands.h"
#include "cuv/metrics.h"
#include "cuv/options.h"

namespace cuv {

struct IslandSolution {
  MatX2d uv;                 // per island vertex, in the input's scale
  int iterations = 0;
  std::vector<int> flipped;  // island face indices
  int boundary_loops = 0;
  DistortionSums distortion;
  std::map<std::string, double> timings;
};

// Throws InputError naming the island if it cannot be flattened.
IslandSolution solve_island(Island& island, const Options& options);

}  // namespace cuv
