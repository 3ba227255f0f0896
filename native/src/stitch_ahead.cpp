#include "cuv/stitch_ahead.h"

#include "cuv/parallel.h"

namespace cuv {

StitchAhead::StitchAhead(const TriMesh& mesh, const LocalFrames& frames,
                         const IslandConstraints& constraints, const IslandContext& context)
    : mesh_(mesh), frames_(frames), constraints_(constraints) {
  const Options& options = *context.options;
  const bool room =
      !(options.memory_limit_mb > 0) || 4 * context.base_bytes < options.memory_limit_mb * 1e6;
  const bool rows = !constraints.groups.empty() || !constraints.pins.empty();
  const bool spare = context.threads > 1 && room;
  ahead_ = !rows && spare;
  analysed_ = rows && spare;
  if (analysed_) {  // the rows' pattern (any theta gives it), its analysis, and A's factor where it applies
    worker_ = std::thread([this, &context] {
      const SerialOpenMp serial_openmp;  // per thread (parallel.h)
      const IslandScope scope(context);
      try {
        stitcher_.emplace(mesh_, frames_, std::vector<double>(mesh_.n_faces(), 0.0), &constraints_, true);
        if (stitcher_->has_rows())  // (A at re-weighting's first weights; pins alone: the pattern)
          stitcher_->factorize_ahead(std::vector<double>(mesh_.n_faces(), 1.0));
        else
          stitcher_->analyse_ahead();
      } catch (...) {
        error_ = std::current_exception();
      }
    });
  }
  if (!ahead_) return;
  blas_.emplace(1);
  order_future_ = order_promise_.get_future();
  worker_ = std::thread([this, &context] {
    const SerialOpenMp serial_openmp;  // per thread (parallel.h)
    const IslandScope scope(context);
    bool ordered = false;
    try {
      // (made here, not before the thread: step 1 is being built meanwhile)
      stitcher_.emplace(mesh_, frames_, std::vector<double>{}, &constraints_, true);
      order_promise_.set_value(stitcher_->order_by_vertices());
      ordered = true;
      stitcher_->factorize_ahead(std::vector<double>(mesh_.n_faces(), 1.0));
    } catch (...) {
      error_ = std::current_exception();
      if (!ordered) order_promise_.set_value({});  // step 1 orders its own
    }
  });
}

const std::vector<int>& StitchAhead::vertex_order() {
  if (order_future_.valid()) order_ = order_future_.get();
  return order_;
}

StitchAhead::~StitchAhead() {
  if (worker_.joinable()) worker_.join();
}

Stitcher& StitchAhead::with_rotations(const std::vector<double>& theta, const IslandConstraints* moved_pins) {
  if (ahead_ || analysed_) {
    worker_.join();
    blas_.reset();
    if (error_) std::rethrow_exception(error_);
    if (stitcher_->set_rotations(theta, moved_pins)) return *stitcher_;
  }
  return stitcher_.emplace(mesh_, frames_, theta, moved_pins ? moved_pins : &constraints_, true);
}

}  // namespace cuv
