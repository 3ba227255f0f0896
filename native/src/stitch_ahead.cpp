#include "cuv/stitch_ahead.h"

namespace cuv {

StitchAhead::StitchAhead(const TriMesh& mesh, const LocalFrames& frames,
                         const IslandConstraints& constraints, const IslandContext& context)
    : mesh_(mesh), frames_(frames), constraints_(constraints) {
  const Options& options = *context.options;
  const bool room =
      !(options.memory_limit_mb > 0) || 4 * context.base_bytes < options.memory_limit_mb * 1e6;
  ahead_ = constraints.groups.empty() && constraints.pins.empty() && context.threads > 1 && room;
  if (!ahead_) return;
  stitcher_.emplace(mesh, frames, std::vector<double>{}, &constraints, true);
  blas_.emplace(1);
  worker_ = std::thread([this, &context] {
    const IslandScope scope(context);
    try {
      stitcher_->factorize_ahead(std::vector<double>(mesh_.n_faces(), 1.0));
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

StitchAhead::~StitchAhead() {
  if (worker_.joinable()) worker_.join();
}

Stitcher& StitchAhead::with_rotations(const std::vector<double>& theta) {
  if (!ahead_) return stitcher_.emplace(mesh_, frames_, theta, &constraints_, true);
  worker_.join();
  blas_.reset();
  if (error_) std::rethrow_exception(error_);
  stitcher_->set_rotations(theta);
  return *stitcher_;
}

}  // namespace cuv
