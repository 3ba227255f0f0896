#pragma once
// Both steps and the re-weighting on one island, in a normalised frame
// (centre at the origin, bounding-box diagonal 1) so that meshes at any
// scale behave like unit meshes; the UVs come back in the input's scale.

#include <map>
#include <string>
#include <vector>

#include "cuv/islands.h"
#include "cuv/lower_constraints.h"
#include "cuv/metrics.h"
#include "cuv/options.h"

namespace cuv {

// Topology (InputError for a closed island or one with handles), then
// normalisation and local frames.
PreparedIsland prepare_island(Island& island);

struct IslandSolution {
  MatX2d uv;                 // per island vertex, in the input's scale
  int iterations = 0;
  std::vector<int> flipped;  // island face indices
  DistortionSums distortion;
  bool placed = false;       // pins fix where the island lies: do not move it
  std::map<std::string, double> timings;
};

IslandSolution solve_island(const Island& island, const PreparedIsland& prepared,
                            const IslandConstraints& constraints, const Options& options);

}  // namespace cuv
