#pragma once
// The paper's re-weighting (§4.2): every face with signed UV area <= 0 gets
// its weight raised by the increment, every non-positive scale multiplier
// gets its weight multiplied by 10, and step 2 is solved again on the same
// pattern (numeric refactorisation only), until nothing is flipped or the
// iteration limit is reached. Constraint rows stay hard throughout.

#include <vector>

#include "cuv/options.h"
#include "cuv/stitch.h"

namespace cuv {

struct InjectivityOutcome {
  MatX2d uv;                 // per island vertex
  int iterations = 0;        // re-weighting solves after the first one
  std::vector<int> flipped;  // faces still flipped at the end
  int bad_scales = 0;        // multipliers still <= 0 at the end
  std::vector<double> seconds;  // wall time of each solve: the first, then one per iteration
};

InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options);

}  // namespace cuv
