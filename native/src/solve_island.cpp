#include "cuv/solve_island.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>

#include "cuv/cancel.h"
#include "cuv/errors.h"
#include "cuv/frames.h"
#include "cuv/injectivity.h"
#include "cuv/refine.h"
#include "cuv/rotations.h"
#include "cuv/stitch.h"
#include "cuv/stitch_ahead.h"
#include "cuv/timer.h"

namespace cuv {
namespace {

void rotate_all(std::vector<double>& theta, double angle) {
  for (double& t : theta) t += angle;
}

// The first axis edge along u (or v): the smallest turn of the whole island.
void align_to_axis(const TriMesh& mesh, const LocalFrames& frames, const AxisEdge& axis,
                   std::vector<double>& theta) {
  const double now = uv_direction(mesh, frames, theta, axis.halfedge);
  const double want = axis.axis == 'u' ? 0.0 : M_PI / 2;
  rotate_all(theta, std::remainder(want - now, M_PI));
}

// The rotation that best maps the free solution's pinned vertices onto the
// pins (complex least squares about their centroids).
double pin_rotation(const MatX2d& uv, const std::vector<PinTarget>& pins) {
  std::complex<double> cu, cp;
  for (const auto& p : pins) {
    cu += std::complex<double>(uv(p.vertex, 0), uv(p.vertex, 1));
    cp += std::complex<double>(p.uv.x(), p.uv.y());
  }
  cu /= double(pins.size());
  cp /= double(pins.size());
  std::complex<double> z;
  for (const auto& p : pins)
    z += std::conj(std::complex<double>(uv(p.vertex, 0), uv(p.vertex, 1)) - cu) *
         (std::complex<double>(p.uv.x(), p.uv.y()) - cp);
  return std::abs(z) > 0 ? std::arg(z) : 0.0;
}

}  // namespace

IslandSolution solve_island(const Island& island, const PreparedIsland& prepared,
                            const IslandConstraints& constraints, const Options& options) {
  IslandSolution out;
  StageTimer timer(out.timings);
  const TriMesh& mesh = island.mesh;
  const LocalFrames& frames = prepared.frames;
  const std::string where = describe_island(island);
  const IslandContext* outer = current_island();
  const IslandContext context{&options, where, outer ? outer->base_bytes : 0.0, outer ? outer->threads : 1};
  const IslandScope scope(context);  // cancel polls and the memory limit inside the stages

  StitchAhead step2(mesh, frames, constraints, context);  // may start step 2 on another thread

  std::map<std::string, double>& profile = out.profile;
  StageTimer detail(profile);
  const RotationSystem system = build_rotation_system(mesh, frames, prepared.topology, &constraints);
  detail.lap("step1_build");
  throw_if_cancelled(options);
  RotationSolveInfo how;
  // (without rows, in step 2's order: its worker orders the vertex graph first)
  const std::vector<double> w = solve_rotations(system, where, &how, step2.vertex_order());
  detail.lap("step1_solve");
  profile[how.method == "spqr" ? "step1_spqr" : "step1_normal_equations"] += 1;
  profile["step1_analyse"] += how.analyse;
  profile["step1_factorize"] += how.factorize;
  profile["step1_cholmod_solve"] += how.solve;
  profile["step1_spqr_seconds"] += how.spqr;
  std::vector<double> theta = propagate_frames(mesh, frames, w);
  // Holds by construction when step 1 is right; a cheap guard against garbage.
  const double mismatch = max_transport_mismatch(mesh, frames, w, theta);
  if (!(mismatch < 1e-6)) {
    throw SolverError("step 1 of " + where + ": frames do not close up (mismatch " +
                      std::to_string(mismatch) + " rad)");
  }
  if (!constraints.axes.empty()) align_to_axis(mesh, frames, constraints.axes.front(), theta);
  detail.lap("step1_frames");
  timer.lap("step1");
  throw_if_cancelled(options);

  auto add_stats = [&](const StitchStats& s) {
    profile["step2_setup"] += s.setup;
    profile["step2_assemble"] += s.assemble;
    profile["step2_analyse"] += s.cholesky.analyse;
    profile["step2_factorize"] += s.cholesky.factorize;
    profile["step2_solve"] += s.cholesky.solve;
    profile["step2_factorizations"] += s.cholesky.factorizations;
    profile["step2_multiplier_solves"] += s.multiplier_solves;
    profile["step2_changed_faces"] += s.changed_faces;
    profile["step2_updates"] += s.updated_solves;
    profile["step2_update"] += s.cholesky.update;
    profile["step2_split_separator"] = std::max(profile["step2_split_separator"], double(s.split_separator));
    profile["step2_factor_nonzeros"] = std::max(profile["step2_factor_nonzeros"],
                                                s.cholesky.factor_nonzeros);
  };
  if (constraints.pins.size() >= 2 && constraints.axes.empty()) {
    Stitcher free(mesh, frames, theta, &constraints, false);
    const StitchResult r = free.solve(std::vector<double>(mesh.n_faces(), 1.0),
                                      std::vector<double>(free.scale_unknowns(), 1.0));
    rotate_all(theta, pin_rotation(r.uv, constraints.pins));
    add_stats(free.stats());
    detail.lap("step2_free");
  }
  Stitcher& stitcher = step2.with_rotations(theta);
  // With rows the local repair is tried early (kEarlyFewFlips, injectivity.h);
  // if it fails, re-weighting goes on from there to kFewFlips.
  Reweighting reweighting(stitcher, mesh, options);
  const size_t few = static_cast<size_t>(kFewFlips * static_cast<double>(mesh.n_faces()));
  const size_t early_few = static_cast<size_t>(kEarlyFewFlips * static_cast<double>(mesh.n_faces()));
  const bool early = stitcher.has_rows() && options.refine;
  InjectivityOutcome stitched = reweighting.run(early ? kEarlyFewFlips : kFewFlips);
  std::optional<StageReport> repaired;
  int early_iterations = 0;
  if (early && stitched.flipped.size() > few && stitched.flipped.size() <= early_few &&
      stitched.iterations < options.max_iterations) {
    timer.lap("step2");
    // (on failure the local scope leaves stitched's map and flips as they were)
    const StageReport local = refine_stage(mesh, frames, prepared.topology, theta, constraints, options,
                                           stitched.uv, stitched.flipped, RepairScope::local);
    timer.lap("refine");
    if (stitched.flipped.empty()) {
      repaired = local;
    } else {
      // (even with no further iteration the full stage is no repeat: it
      // grows the clusters the early try gives up on, StuckCluster)
      early_iterations = local.refine_iterations;
      stitched = reweighting.run(kFewFlips);
    }
  }
  add_stats(stitcher.stats());
  detail.skip();
  if (!stitched.seconds.empty()) profile["step2_first"] += stitched.seconds.front();
  for (size_t k = 1; k < stitched.seconds.size(); ++k) {
    profile["step2_reweighting"] += stitched.seconds[k];
    out.step2_iterations.push_back(stitched.seconds[k]);
  }
  timer.lap("step2");
  throw_if_cancelled(options);
  if (!repaired) {
    repaired = refine_stage(mesh, frames, prepared.topology, theta, constraints, options, stitched.uv,
                            stitched.flipped);
    repaired->refine_iterations += early_iterations;
  }
  out.stage = *repaired;
  timer.lap("refine");
  throw_if_cancelled(options);

  out.distortion = distortion_sums(mesh, frames, stitched.uv);
  out.uv = stitched.uv * prepared.scale;
  out.iterations = stitched.iterations;
  out.flipped = std::move(stitched.flipped);
  out.placed = !constraints.pins.empty();
  timer.lap("metrics");
  return out;
}

}  // namespace cuv
