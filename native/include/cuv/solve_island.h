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
#include "cuv/refine_stage.h"

namespace cuv {

// Topology (InputError for a closed island or one with handles), then
// normalisation and local frames.
PreparedIsland prepare_island(Island& island);

// The same for an island from partition_along_seams: builds its mesh on the
// normalised positions first; with `threads` >= 2 and at least
// kFramesBesideFaces faces, the faces' frames are computed on a second
// thread beside the mesh's construction (bunny00, 75k faces: OpenMesh's 25
// ms beside the frames' 13).
// The result is bit for bit prepare_island's on cut_along_seams' island.
PreparedIsland build_and_prepare_island(Island& island, const MatX3d& vertices, int threads);
constexpr size_t kFramesBesideFaces = 2000;

struct IslandSolution {
  MatX2d uv;                 // per island vertex, in the input's scale
  int iterations = 0;
  std::vector<int> flipped;  // island face indices
  DistortionSums distortion;
  bool placed = false;       // pins fix where the island lies: do not move it
  StageReport stage;         // re-weighting or refinement, and the energy before and after
  std::map<std::string, double> timings;
  // Finer figures for the benchmark (seconds, or counts where named so):
  // step1_build, step1_solve (of which step1_analyse, step1_factorize,
  // step1_cholmod_solve, step1_spqr_seconds), step1_frames,
  // step1_normal_equations (count), step1_spqr (count), step2_setup, step2_assemble, step2_analyse,
  // step2_factorize, step2_solve, step2_factorizations (count),
  // step2_multiplier_solves (count), step2_changed_faces (count),
  // step2_updates (count: low-rank updates instead of refactorisations),
  // step2_update (their seconds),
  // step2_first, step2_reweighting, step2_factor_nonzeros (count).
  std::map<std::string, double> profile;
  std::vector<double> step2_iterations;  // seconds of each re-weighting solve
};

IslandSolution solve_island(const Island& island, const PreparedIsland& prepared,
                            const IslandConstraints& constraints, const Options& options);

}  // namespace cuv
