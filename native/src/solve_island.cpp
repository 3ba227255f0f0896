#include "cuv/solve_island.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>

#include "cuv/cancel.h"
#include "cuv/errors.h"
#include "cuv/face_system.h"
#include "cuv/frames.h"
#include "cuv/injectivity.h"
#include "cuv/metrics.h"
#include "cuv/pin_frame.h"
#include "cuv/refine_stage.h"
#include "cuv/rotations.h"
#include "cuv/stitch.h"
#include "cuv/stitch_ahead.h"
#include "cuv/timer.h"

namespace cuv {
namespace {

// Up to this many faces step 1 computes the faces' shapes for the refine
// stage while it waits for step 2's order. Above, there is no such wait
// (a 1M grid: the order came 120 ms after step 1's rows, the tree and the
// shapes took 140-200 ms) and the shapes, 72 bytes a face, would be held
// through steps 1 and 2: the solve took 2.2-2.8 s over four runs, 2.6-3.1
// s with them ahead.
constexpr size_t kShapesAheadUpTo = 400000;

void rotate_all(std::vector<double>& theta, double angle) {
  for (double& t : theta) t += angle;
}

// The first axis edge along u (or v): the smallest turn of the whole island.
void align_to_axis(const TriMesh& mesh, const LocalFrames& frames, const AxisEdge& axis,
                   std::vector<double>& theta) {
  const double now = uv_direction(mesh, frames, theta, axis.halfedge);
  rotate_all(theta, std::remainder(axis_angle(axis.axis, axis.sense) - now, axis_period(axis.sense)));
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
  // The caller's context (threads, the failed flag, idle workers), named for this island.
  IslandContext context = outer ? *outer : IslandContext{};
  context.options = &options;
  context.island = where;
  const IslandScope scope(context);  // cancel polls and the memory limit inside the stages

  std::optional<IslandConstraints> framed;  // the pins in their frame (PinFrame), outliving step2
  StitchAhead step2(mesh, frames, constraints, context);  // may start step 2 on another thread

  std::map<std::string, double>& profile = out.profile;
  StageTimer detail(profile);
  RotationSystem system = build_rotation_system(mesh, frames, prepared.topology, &constraints);
  system.source_vertex = &island.source_vertex;  // (its messages name input vertices)
  detail.lap("step1_build");
  throw_if_cancelled(options);
  // What needs the mesh alone, while step 2's worker orders the vertex
  // graph: the frames' spanning tree, and the faces' shapes for the refine stage.
  std::optional<FrameTree> tree = frame_tree(mesh, frames);
  std::vector<FaceGeometry> face_shapes;
  if (mesh.n_faces() <= kShapesAheadUpTo) face_shapes = face_geometry(mesh, frames);
  const std::vector<FaceGeometry>* shapes = face_shapes.empty() ? nullptr : &face_shapes;
  detail.lap("step1_meanwhile");
  RotationSolveInfo how;
  // (without rows, in step 2's order: its worker orders the vertex graph first)
  const std::vector<double> w = solve_rotations(system, where, &how, step2.vertex_order());
  detail.lap("step1_solve");
  profile[how.method == "spqr" ? "step1_spqr" : "step1_normal_equations"] += 1;
  profile["step1_analyse"] += how.analyse;
  profile["step1_factorize"] += how.factorize;
  profile["step1_cholmod_solve"] += how.solve;
  profile["step1_spqr_seconds"] += how.spqr;
  std::vector<double> theta = propagate_frames(*tree, w);
  // Holds by construction when step 1 is right; a cheap guard against garbage.
  const double mismatch = max_transport_mismatch(*tree, w, theta);
  tree.reset();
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
  PinFrame pin_frame;
  if (constraints.pins.size() >= 2) {
    const std::optional<double> pinned =
        constraints.axes.empty() ? turn_to_pinned_edges(mesh, frames, theta, constraints) : std::nullopt;
    if (pinned) rotate_all(theta, *pinned);
    Stitcher free(mesh, frames, theta, &constraints, false);
    const StitchResult r = free.solve(std::vector<double>(mesh.n_faces(), 1.0),
                                      free.initial_scale_weights());
    // (a line along an axis holds the turn modulo pi, one with a sense outright)
    PinTurn turn = PinTurn::free;
    if (pinned || (!constraints.axes.empty() && constraints.axes.front().sense)) turn = PinTurn::none;
    else if (!constraints.axes.empty()) turn = PinTurn::half;
    pin_frame = fit_pins(r.uv, constraints.pins, turn);
    rotate_all(theta, pin_frame.angle);
    framed.emplace(in_pin_frame(constraints, pin_frame));
    add_stats(free.stats());
    detail.lap("step2_free");
  }
  const IslandConstraints& held = framed ? *framed : constraints;  // from step 2 on
  Stitcher& stitcher = step2.with_rotations(theta, framed ? &*framed : nullptr);
  // With rows the local repair is tried early (kEarlyFewFlips, injectivity.h);
  // if it fails, re-weighting goes on from there to kFewFlips.
  Reweighting reweighting(stitcher, mesh, options);
  const size_t few = static_cast<size_t>(kFewFlips * static_cast<double>(mesh.n_faces()));
  const size_t early_few = static_cast<size_t>(kEarlyFewFlips * static_cast<double>(mesh.n_faces()));
  const bool early = stitcher.has_rows() && options.refine;
  InjectivityOutcome stitched = reweighting.run(early ? kEarlyFewFlips : kFewFlips);
  // Once another island has failed, the unwrap returns no map: what only
  // mends this one is skipped, or stops (Abandoned) where it has begun.
  // Re-weighting runs on: its polish checks the rows, and with re-weighting
  // cut short that check found conflicts on cheese that were none (its
  // multipliers not yet settled), where the rows hold after re-weighting.
  if (map_unwanted()) return out;
  IslandContext mending = context;
  mending.abandon = context.map_unwanted;
  auto mend = [&](RepairScope scope) -> std::optional<StageReport> {
    const IslandScope mending_scope(mending);
    try {
      return refine_stage(mesh, frames, prepared.topology, theta, held, options, stitched.uv, stitched.flipped,
                          scope, shapes);
    } catch (const Abandoned&) {
      return std::nullopt;
    }
  };
  std::optional<StageReport> repaired;
  int early_iterations = 0;
  if (early && stitched.flipped.size() > few && stitched.flipped.size() <= early_few &&
      stitched.iterations < options.max_iterations) {
    timer.lap("step2");
    // (on failure the local scope leaves stitched's map and flips as they were)
    const std::optional<StageReport> local = mend(RepairScope::local);
    if (!local) return out;
    timer.lap("refine");
    if (stitched.flipped.empty()) {
      repaired = local;
    } else {
      // (even with no further iteration the full stage is no repeat: it
      // grows the clusters the early try gives up on, StuckCluster)
      early_iterations = local->refine_iterations;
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
    repaired = mend(RepairScope::local_then_whole_island);
    if (!repaired) return out;
    repaired->refine_iterations += early_iterations;
  }
  out.stage = *repaired;
  timer.lap("refine");
  throw_if_cancelled(options);

  const MatX2d uv = (pin_frame.scale * stitched.uv).rowwise() + pin_frame.centre.transpose();
  const FaceDistortion jacobians = face_distortion(mesh, frames, uv);  // (for both below)
  out.distortion = distortion_sums(frames, jacobians);
  out.uv = uv * prepared.scale;
  out.iterations = stitched.iterations;
  // A face squeezed to a sliver is reported with the flipped ones: on
  // femur six one-edge lines between four vertices held triangles at 1e-11
  // of their area, which float32 stores as none. (The repair does not look
  // for them: constraints hold them there.)
  const std::vector<int> collapsed = collapsed_faces(jacobians);
  std::sort(stitched.flipped.begin(), stitched.flipped.end());
  std::set_union(stitched.flipped.begin(), stitched.flipped.end(), collapsed.begin(), collapsed.end(),
                 std::back_inserter(out.flipped));
  out.placed = !constraints.pins.empty();
  timer.lap("metrics");
  return out;
}

}  // namespace cuv
