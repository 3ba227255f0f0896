#include "cuv/injectivity.h"

#include "cuv/metrics.h"

namespace cuv {

InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options) {
  std::vector<double> weight(mesh.n_faces(), 1.0);
  InjectivityOutcome out;
  out.uv = stitcher.solve(weight);
  out.flipped = flipped_faces(mesh, out.uv);
  while (!out.flipped.empty() && out.iterations < options.max_iterations) {
    for (int f : out.flipped) weight[f] += options.flip_weight_increment;
    out.uv = stitcher.solve(weight);
    out.flipped = flipped_faces(mesh, out.uv);
    ++out.iterations;
  }
  return out;
}

}  // namespace cuv
