#include "cuv/injectivity.h"

#include <algorithm>
#include <chrono>

#include "cuv/cancel.h"
#include "cuv/metrics.h"
#include "cuv/timer.h"

namespace cuv {

const char* reweighting_name(Options::Reweighting schedule) {
  switch (schedule) {
    case Options::Reweighting::additive: return "additive";
    case Options::Reweighting::multiplicative: return "multiplicative";
    case Options::Reweighting::neighbourhood: return "neighbourhood";
  }
  return "?";
}

bool parse_reweighting(const std::string& name, Options::Reweighting& schedule) {
  for (auto s : {Options::Reweighting::additive, Options::Reweighting::multiplicative,
                 Options::Reweighting::neighbourhood}) {
    if (name == reweighting_name(s)) {
      schedule = s;
      return true;
    }
  }
  return false;
}

namespace {

// Faces whose weight an iteration raises: the flipped ones and, with the
// neighbourhood schedule, their edge neighbours; each once.
std::vector<int> faces_to_raise(const TriMesh& mesh, const std::vector<int>& flipped,
                                Options::Reweighting schedule, std::vector<char>& mark) {
  std::vector<int> faces;
  auto add = [&](int f) {
    if (!mark[f]) {
      mark[f] = 1;
      faces.push_back(f);
    }
  };
  for (int f : flipped) add(f);
  if (schedule == Options::Reweighting::neighbourhood) {
    for (int f : flipped)
      for (auto g : mesh.ff_range(mesh.face_handle(f))) add(g.idx());
  }
  for (int f : faces) mark[f] = 0;
  return faces;
}

}  // namespace

Reweighting::Reweighting(Stitcher& stitcher, const TriMesh& mesh, const Options& options)
    : stitcher_(stitcher),
      mesh_(mesh),
      options_(options),
      face_weight_(mesh.n_faces(), 1.0),
      scale_weight_(stitcher.initial_scale_weights()),
      mark_(mesh.n_faces(), 0) {}

// One step-2 solve: records its UVs, flipped faces, bad scales and time (a
// polish's time is its solve's: added to the last entry).
template <class Step>
void Reweighting::take(Step step, bool polish) {
  const auto start = std::chrono::steady_clock::now();
  StitchResult r = step();
  out_.flipped = flipped_faces(mesh_, r.uv);
  out_.uv = std::move(r.uv);
  bad_.clear();
  for (Eigen::Index a = 0; a < r.alpha.size(); ++a)
    if (!(r.alpha(a) > 0)) bad_.push_back(static_cast<int>(a));
  out_.bad_scales = static_cast<int>(bad_.size());
  const double seconds = seconds_since(start);
  if (polish) out_.seconds.back() += seconds;
  else out_.seconds.push_back(seconds);
}

const InjectivityOutcome& Reweighting::run(double few_fraction) {
  const bool additive = options_.reweighting == Options::Reweighting::additive;
  if (counts_.empty()) {
    take([&] { return stitcher_.solve(face_weight_, scale_weight_, Stitcher::Accuracy::draft); }, false);
    counts_.push_back(out_.flipped.size());
  }
  // With the refinement on, stop once the flips are few or stalled (the
  // local repair takes them); without it, re-weighting is all there is.
  const size_t few = static_cast<size_t>(few_fraction * static_cast<double>(mesh_.n_faces()));
  const bool repair_follows = options_.refine && options_.refine_iterations > 0;
  auto leave_to_repair = [&] {
    if (!repair_follows || !bad_.empty()) return false;
    const size_t now = out_.flipped.size();
    const size_t window = stitcher_.has_rows() ? kStallIterations : kStallIterationsWithoutRows;
    const bool stalled = counts_.size() > window &&
                         now > kProgress * static_cast<double>(counts_[counts_.size() - 1 - window]);
    return now <= few || stalled;
  };
  auto go_on = [&] {
    return (!out_.flipped.empty() || !bad_.empty()) && out_.iterations < options_.max_iterations &&
           !leave_to_repair();
  };
  // Every solve is a draft (stitch.h), the first one included (from no
  // multipliers an exact solve took 4-5 multiplier solves, a draft 1: the
  // same iterations, step 2 + repair with the constraint sets 7.43 -> 7.29
  // s over the 16 real meshes); the one re-weighting stops at is polished
  // to round-off (checking that the rows can all hold), and re-weighting
  // resumes if that changed its verdict.
  auto solve_again = [&] {
    throw_if_cancelled(options_);
    for (int a : bad_) scale_weight_[a] *= 10;
    take([&] { return stitcher_.solve(face_weight_, scale_weight_, Stitcher::Accuracy::draft); }, false);
    counts_.push_back(out_.flipped.size());
  };
  int scale_solves = 0;  // past the limit, at most kScaleSolvesPastLimit in all
  while (true) {
    while (go_on()) {
      for (int f : faces_to_raise(mesh_, out_.flipped, options_.reweighting, mark_)) {
        const double raised = additive ? face_weight_[f] + options_.flip_weight_increment
                                       : face_weight_[f] * kReweightingFactor;
        face_weight_[f] = std::min(raised, kMaxFaceWeight);
      }
      solve_again();
      ++out_.iterations;
    }
    // (bad scales left here mean the limit: go_on stops for nothing else with them)
    for (; scale_solves < kScaleSolvesPastLimit && repair_follows && !bad_.empty(); ++scale_solves) solve_again();
    if (!stitcher_.needs_polish()) break;
    take([&] { return stitcher_.polish(); }, true);
    counts_.back() = out_.flipped.size();
  }
  return out_;
}

InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options) {
  Reweighting reweighting(stitcher, mesh, options);
  return reweighting.run(kFewFlips);
}

}  // namespace cuv
