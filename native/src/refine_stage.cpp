#include "cuv/refine_stage.h"

#include <cmath>
#include <limits>
#include <optional>

#include "cuv/cancel.h"
#include "cuv/edge_rows.h"
#include "cuv/local_repair.h"
#include "cuv/metrics.h"
#include "cuv/parallel.h"
#include "cuv/refine.h"
#include "cuv/tutte.h"
#include "cuv/untangle.h"

namespace cuv {
namespace {

MatX2d scaled_tutte(const TriMesh& mesh, const LocalFrames& frames, const Topology& topology) {
  MatX2d start = tutte_embedding(mesh, topology);
  double area2 = 0, area3 = 0;  // at the mesh's own scale, where the energy is lowest
  for (auto f : mesh.faces()) {
    area2 += signed_uv_area(mesh, start, f);
    area3 += frames.area[f.idx()];
  }
  return start * std::sqrt(area3 / area2);
}

// How far the constraint that shrank most has shrunk: over the groups of
// constrained edges, the least ratio of UV length to 3D length, over the
// whole map's (area) ratio. An untangling that cannot unflip the faces
// about a line may shrink the line to almost nothing instead (two lines at
// 350 degrees on a flat grid: to 1e-7 of its size, 5 faces left flipped).
// Below kLeastConstraintSize a constraint is given up in all but name, the
// faces about it crushed as badly as flipped ones, and its map is not kept.
// (Kept on man with its lines along u and v in turn: 0.04 and 0.14, 19
// faces and 1 left flipped, against 7010 re-weighting left.)
constexpr double kLeastConstraintSize = 1e-2;
double least_constraint_size(const TriMesh& mesh, const LocalFrames& frames, const IslandConstraints& constraints,
                             const MatX2d& uv) {
  double area2 = 0, area3 = 0;
  for (auto f : mesh.faces()) {
    area2 += std::abs(signed_uv_area(mesh, uv, f));
    area3 += frames.area[f.idx()];
  }
  const double scale = std::sqrt(area2 / area3);
  double least = std::numeric_limits<double>::infinity();
  for (const EdgeGroup& g : constraints.groups) {
    double l2 = 0, l3 = 0;
    for (auto h : g.halfedges) {
      l2 += (uv.row(mesh.to_vertex_handle(h).idx()) - uv.row(mesh.from_vertex_handle(h).idx())).norm();
      l3 += mesh.calc_edge_length(h);
    }
    if (l3 > 0) least = std::min(least, l2 / (l3 * scale));
  }
  return least;
}

// The whole-island untangling from the re-weighted map, and beside it,
// where the island has a thread to spare (the islands' workers that ran
// out of islands count: cancel.h), the one from the Tutte map that follows
// it when it fails; abandoned as soon as the first comes right. Either
// way the stage takes them in that order, so its map does not depend on
// the threads. femur's island of 4480 faces, both failing, on its own:
// 1.2 s in turn. `from_tutte` is left empty where it did not run to its end.
template <class Untangle, class TutteStart>
UntangleResult untangle_both(const Untangle& untangle_whole, const MatX2d& map, const TutteStart& tutte_start,
                             const Options& options, std::optional<UntangleResult>& from_tutte) {
  if (island_threads_now() < 2) return untangle_whole(map);
  UntangleResult from_map;
  const BlasThreads blas(1);
  const bool done = run_with_ahead(
      2, options,
      [&] {
        from_map = untangle_whole(map);
        return !from_map.success;
      },
      [&] { from_tutte = untangle_whole(tutte_start()); });
  if (!done) from_tutte.reset();  // if it is needed it runs again in turn
  return from_map;
}

}  // namespace

StageReport refine_stage(const TriMesh& mesh, const LocalFrames& frames, const Topology& topology,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         const Options& options, MatX2d& uv, std::vector<int>& flipped,
                         RepairScope scope, const std::vector<FaceGeometry>* made) {
  StageReport report;
  std::vector<FaceGeometry> own;
  if (!made) own = face_geometry(mesh, frames);
  const std::vector<FaceGeometry>& faces = made ? *made : own;  // once for every stage
  const int n = static_cast<int>(mesh.n_vertices());
  report.energy_before = symmetric_dirichlet(faces, uv);
  report.energy_after = report.energy_before;
  const bool wanted = flipped.empty() ? options.minimize_distortion : options.refine;
  if (!wanted || options.refine_iterations <= 0) return report;
  const EdgeRows rows = build_edge_rows(mesh, frames, theta, constraints, true);
  // Flipped faces left: first where they are (local_repair.h).
  LocalRepair local;
  if (!flipped.empty()) {
    const MatX2d uv_before = scope == RepairScope::local ? uv : MatX2d();
    const std::vector<int> flipped_before = scope == RepairScope::local ? flipped : std::vector<int>();
    // (the local scope's caller resumes re-weighting where a cluster is stuck)
    local = repair_flips_locally(mesh, faces, rows, options, uv, flipped,
                                 scope == RepairScope::local ? StuckCluster::give_up : StuckCluster::grow);
    if (!local.success && scope == RepairScope::local) {  // as it came: the caller goes on another way
      uv = uv_before;
      flipped = flipped_before;
      report.refine_iterations = local.iterations;
      return report;
    }
    if (local.success) {
      report.stage = "local untangle";
      report.refine_iterations = local.iterations;
      report.energy_after = symmetric_dirichlet(faces, uv);
    }
  }
  if (flipped.empty()) {
    if (local.success && !options.minimize_distortion) return report;
    const RefineResult r = refine_flip_free(faces, n, rows, uv, options.refine_iterations,
                                            options.refine_tolerance);
    report.refine_iterations += r.iterations;
    if (r.success && r.energy_end < report.energy_after) {
      uv = r.uv;
      report.stage = local.success ? "local untangle+refinement" : "refinement";
      report.energy_after = r.energy_end;
    }
    return report;
  }
  // Still flipped: untangle the whole island with the rows hard, from the
  // re-weighted map (it satisfies them) and else from a Tutte map projected
  // onto them; then refine. Without rows the Tutte start alone is flip-free:
  // refine from it.
  const bool constrained = rows.C.rows() > 0;
  int untangle_iterations = local.iterations;
  auto take = [&](const MatX2d& map, int iterations, const char* stage, double energy) {
    uv = map;
    flipped.clear();
    report.stage = stage;
    report.refine_iterations = untangle_iterations + iterations;
    report.energy_after = energy;
  };
  // The map with the fewest flipped faces an untangling left, its rows holding.
  MatX2d fewest;
  std::vector<int> fewest_flipped = flipped;
  // The last resort takes its whole budget: the count of inverted faces
  // rises and falls as eps comes down (three lines from a vertex of
  // mannequin-devil at 30 and 120 degrees: 376 inverted at step 24, 1075
  // at 48, none at 119), and a patience on that count stopped it short.
  auto untangle_whole = [&](const MatX2d& start) {
    UntangleSchedule whole;
    whole.patience = options.untangle_iterations;
    return untangle(faces, n, rows, start, options.untangle_iterations, nullptr, &whole);
  };
  // Takes the untangling from a start as the stage's map, refined, if it
  // came out flip-free; else keeps it if it has the fewest flipped faces yet.
  auto settle = [&](const UntangleResult& u) {
    untangle_iterations += u.iterations;
    if (!u.success) {
      if (u.violation < 1e-10 && (u.alpha.array() > 0).all()) {
        std::vector<int> left = flipped_faces(mesh, u.uv);
        const bool kept_up = least_constraint_size(mesh, frames, constraints, u.uv) >= kLeastConstraintSize;
        if (left.size() < fewest_flipped.size() && kept_up) fewest = u.uv, fewest_flipped = std::move(left);
      }
      return false;
    }
    const RefineResult r = refine_flip_free(faces, n, rows, u.uv, options.refine_iterations,
                                            options.refine_tolerance);
    if (r.success && r.energy_end <= r.energy_start)
      take(r.uv, r.iterations, "untangle+refinement", r.energy_end);
    else
      take(u.uv, 0, "untangle", symmetric_dirichlet(faces, u.uv));
    return true;
  };
  if (constrained) {
    if (options.untangle_iterations > 0) {
      // (the refinement from the infeasible Tutte map takes steps towards the
      // rows too short to reach them: untangle from its projection instead)
      auto tutte_start = [&] { return fit_to_rows(rows, scaled_tutte(mesh, frames, topology)); };
      std::optional<UntangleResult> from_tutte;
      const UntangleResult from_map = untangle_both(untangle_whole, uv, tutte_start, options, from_tutte);
      if (settle(from_map)) return report;
      if (!from_tutte) from_tutte = untangle_whole(tutte_start());
      if (settle(*from_tutte)) return report;
    }
    report.refine_iterations = untangle_iterations;
    if (fewest.rows() > 0) {  // fewer flipped faces than re-weighting left, not none
      uv = fewest;
      flipped = fewest_flipped;
      report.stage = "untangle, flipped faces left";
      report.energy_after = symmetric_dirichlet(faces, uv);
    }
    return report;
  }
  const MatX2d tutte = scaled_tutte(mesh, frames, topology);
  const RefineResult r = refine_flip_free(faces, n, rows, tutte, options.refine_iterations,
                                          options.refine_tolerance);
  report.refine_iterations = r.iterations;
  if (r.success) take(r.uv, r.iterations, "refinement", r.energy_end);
  return report;
}

}  // namespace cuv
