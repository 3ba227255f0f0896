#pragma once
// Solver options; every field has the default the CLI and the module use.

namespace cuv {

struct SolveControl;  // cuv/cancel.h
class IslandCache;    // cuv/island_cache.h

struct Options {
  // Re-weighting iterations against flipped triangles (paper §4.2); with
  // `refine`, re-weighting may stop sooner and leave the last flips to the
  // local repair (injectivity.h says when).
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
  // Newton iterations of the untangling (constraints hard) that precedes the
  // refinement where re-weighting leaves flipped faces (untangle.h).
  int untangle_iterations = 200;
  // The refinement stops when an iteration lowers the energy by less than
  // this fraction (most of the gain comes in the first few iterations).
  double refine_tolerance = 1e-3;
  // Cancel flag and progress, shared with the caller (cuv/cancel.h); none: not cancellable.
  SolveControl* control = nullptr;
  // Islands solved by earlier unwraps of the same mesh, reused where an
  // island's input is the same, and kept for the next (cuv/island_cache.h).
  IslandCache* cache = nullptr;
  // Refuse (MemoryLimitError) before allocating more than this, estimated
  // from the mesh size and each factorisation's symbolic analysis (0: no limit).
  double memory_limit_mb = 0;
  // How re-weighting raises the weights of flipped triangles (injectivity.h
  // says what each schedule does and why the default): "multiplicative"
  // doubles each flipped face's weight, "additive" is the paper's
  // (+flip_weight_increment on each flipped face), "neighbourhood" doubles
  // the weights of the flipped faces and of their edge neighbours.
  enum class Reweighting { additive, multiplicative, neighbourhood };
  Reweighting reweighting = Reweighting::multiplicative;
};

}  // namespace cuv
