#pragma once
// Solver options; every field has the default the CLI and the module use.

namespace cuv {

struct Options {
  // Re-weighting iterations against flipped triangles (paper §4.2).
  int max_iterations = 40;
  // Added to a flipped triangle's weight in each re-weighting iteration.
  double flip_weight_increment = 5.0;
  // Solve islands on this many threads (0: hardware concurrency).
  int threads = 0;
  // Where re-weighting leaves flipped faces, the flip-free refinement
  // (symmetric Dirichlet with a barrier, constraints hard) from a Tutte start.
  bool refine = true;
  // Refine every island, also flip-free ones: the lowest stretch with the
  // constraints still exact ("minimise distortion, keep constraints").
  bool minimize_distortion = false;
  // Iterations of the refinement.
  int refine_iterations = 100;
};

}  // namespace cuv
