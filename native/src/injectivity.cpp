#include "cuv/injectivity.h"

#include <chrono>

#include "cuv/metrics.h"

namespace cuv {

InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options) {
  std::vector<double> face_weight(mesh.n_faces(), 1.0);
  std::vector<double> scale_weight(stitcher.scale_unknowns(), 1.0);
  InjectivityOutcome out;
  std::vector<int> bad;
  auto solve = [&] {
    const auto start = std::chrono::steady_clock::now();
    StitchResult r = stitcher.solve(face_weight, scale_weight);
    out.flipped = flipped_faces(mesh, r.uv);
    out.uv = std::move(r.uv);
    bad.clear();
    for (Eigen::Index a = 0; a < r.alpha.size(); ++a)
      if (!(r.alpha(a) > 0)) bad.push_back(static_cast<int>(a));
    out.bad_scales = static_cast<int>(bad.size());
    out.seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  solve();
  while ((!out.flipped.empty() || !bad.empty()) && out.iterations < options.max_iterations) {
    for (int f : out.flipped) face_weight[f] += options.flip_weight_increment;
    for (int a : bad) scale_weight[a] *= 10;
    solve();
    ++out.iterations;
  }
  return out;
}

}  // namespace cuv
