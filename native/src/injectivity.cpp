#include "cuv/injectivity.h"

#include <algorithm>
#include <chrono>

#include "cuv/cancel.h"
#include "cuv/metrics.h"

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

InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options) {
  std::vector<double> face_weight(mesh.n_faces(), 1.0);
  std::vector<double> scale_weight(stitcher.scale_unknowns(), 1.0);
  std::vector<char> mark(mesh.n_faces(), 0);
  InjectivityOutcome out;
  std::vector<int> bad;
  // Runs one step-2 solve and records its UVs, flipped faces, bad scales
  // and time (a polish's time is its solve's: added to the last entry).
  auto take = [&](auto step, bool polish) {
    const auto start = std::chrono::steady_clock::now();
    StitchResult r = step();
    out.flipped = flipped_faces(mesh, r.uv);
    out.uv = std::move(r.uv);
    bad.clear();
    for (Eigen::Index a = 0; a < r.alpha.size(); ++a)
      if (!(r.alpha(a) > 0)) bad.push_back(static_cast<int>(a));
    out.bad_scales = static_cast<int>(bad.size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (polish) out.seconds.back() += seconds;
    else out.seconds.push_back(seconds);
  };
  const bool additive = options.reweighting == Options::Reweighting::additive;
  take([&] { return stitcher.solve(face_weight, scale_weight); }, false);
  // With the refinement on, stop once the flips are few or stalled (the
  // local repair takes them); without it, re-weighting is all there is.
  const size_t few = static_cast<size_t>(kFewFlips * static_cast<double>(mesh.n_faces()));
  std::vector<size_t> counts{out.flipped.size()};
  auto leave_to_repair = [&] {
    if (!options.refine || options.refine_iterations <= 0 || !bad.empty()) return false;
    const size_t now = out.flipped.size();
    const bool stalled = counts.size() > kStallIterations &&
                         now > kProgress * static_cast<double>(counts[counts.size() - 1 - kStallIterations]);
    return now <= few || stalled;
  };
  auto go_on = [&] {
    return (!out.flipped.empty() || !bad.empty()) && out.iterations < options.max_iterations &&
           !leave_to_repair();
  };
  // Intermediate solves are drafts (stitch.h); the one re-weighting stops
  // at is polished to round-off, and re-weighting resumes if that changed
  // its verdict.
  while (true) {
    while (go_on()) {
      throw_if_cancelled(options);
      for (int f : faces_to_raise(mesh, out.flipped, options.reweighting, mark)) {
        const double raised = additive ? face_weight[f] + options.flip_weight_increment
                                       : face_weight[f] * kReweightingFactor;
        face_weight[f] = std::min(raised, kMaxFaceWeight);
      }
      for (int a : bad) scale_weight[a] *= 10;
      take([&] { return stitcher.solve(face_weight, scale_weight, Stitcher::Accuracy::draft); }, false);
      ++out.iterations;
      counts.push_back(out.flipped.size());
    }
    if (!stitcher.needs_polish()) break;
    take([&] { return stitcher.polish(); }, true);
    counts.back() = out.flipped.size();
  }
  return out;
}

}  // namespace cuv
