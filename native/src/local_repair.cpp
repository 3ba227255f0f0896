#include "cuv/local_repair.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>
#include <unordered_map>

#include "cuv/cancel.h"
#include "cuv/face_system.h"
#include "cuv/metrics.h"
#include "cuv/parallel.h"
#include "cuv/refine.h"
#include "cuv/row_projector.h"
#include "cuv/union_find.h"
#include "cuv/untangle.h"

namespace cuv {
namespace {

// SLIM iterations on a repaired patch. Measured on the real meshes after 3,
// 5 and 8 re-weighting iterations (armadillo, bunny00, diplodocus, man,
// mannequin-devil): 3 iterations left the same isometric distortion as 10
// or 100 (within 0.01; often lower, since SLIM lowers the symmetric
// Dirichlet energy instead) at a fraction of the time.
constexpr int kPatchRefineIterations = 3;

// The free vertices of one round (2, 4, 8, ... rings around the flipped
// faces still to repair), split where no face joins them: each cluster is
// repaired on its own, so an easy one is not held back by a hard one and
// each system is small. Patches of different clusters share no face and
// no free vertex, so the order they are repaired in does not matter.
struct Clusters {
  std::vector<int> of_vertex;               // cluster of each free island vertex, -1 if fixed
  std::vector<std::vector<int>> faces;      // per cluster: island faces touching its free vertices
  std::vector<std::vector<int>> flipped;    // per cluster: its flipped faces
};

// Vertices within `rings` edge rings of the flipped faces' corners.
std::vector<char> free_vertices(const TriMesh& mesh, const std::vector<int>& flipped, int rings) {
  std::vector<char> free(mesh.n_vertices(), 0);
  std::vector<int> frontier, next;
  for (int f : flipped)
    for (auto v : mesh.fv_range(mesh.face_handle(f)))
      if (!free[v.idx()]) {
        free[v.idx()] = 1;
        frontier.push_back(v.idx());
      }
  for (int r = 0; r < rings && !frontier.empty(); ++r) {
    next.clear();
    for (int v : frontier)
      for (auto w : mesh.vv_range(mesh.vertex_handle(v)))
        if (!free[w.idx()]) {
          free[w.idx()] = 1;
          next.push_back(w.idx());
        }
    frontier.swap(next);
  }
  return free;
}

Clusters split_clusters(const std::vector<FaceGeometry>& faces, const std::vector<char>& free,
                        const std::vector<int>& flipped) {
  const int n = static_cast<int>(free.size());
  UnionFind sets(n);
  for (const FaceGeometry& d : faces)
    for (int k = 0; k < 2; ++k)
      for (int l = k + 1; l < 3; ++l)
        if (free[d.v[k]] && free[d.v[l]]) sets.unite(d.v[k], d.v[l]);
  Clusters out;
  out.of_vertex.assign(n, -1);
  std::vector<int> of_root(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!free[v]) continue;
    int& c = of_root[sets.find(v)];
    if (c < 0) c = static_cast<int>(out.faces.size()), out.faces.emplace_back();
    out.of_vertex[v] = c;
  }
  out.flipped.resize(out.faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    for (int v : faces[f].v)
      if (out.of_vertex[v] >= 0) {
        out.faces[out.of_vertex[v]].push_back(static_cast<int>(f));
        break;
      }
  for (int f : flipped) out.flipped[out.of_vertex[faces[f].v[0]]].push_back(f);
  return out;
}

// One cluster's faces over their own vertex numbering.
struct Patch {
  std::vector<FaceGeometry> faces;  // corners numbered in `vertex`
  std::vector<int> face;            // island face of each patch face
  std::vector<int> vertex;          // island vertex of each patch vertex
  std::vector<char> free;           // per patch vertex: free (else pinned where it is)
  std::unordered_map<int, int> local;  // patch vertex of each island vertex in the patch
};

Patch make_patch(const std::vector<FaceGeometry>& island_faces, const Clusters& clusters, int c) {
  Patch p;
  for (int f : clusters.faces[c]) {
    FaceGeometry local = island_faces[f];
    for (int& v : local.v) {
      const auto [it, added] = p.local.emplace(v, static_cast<int>(p.vertex.size()));
      if (added) {
        p.vertex.push_back(v);
        p.free.push_back(clusters.of_vertex[v] == c);
      }
      v = it->second;
    }
    p.faces.push_back(local);
    p.face.push_back(f);
  }
  return p;
}

// The island's rows that touch a free patch vertex, over the patch's
// unknowns [u; v; free scales]: a scale stays free only if every row it
// appears in is kept (else it keeps its value alpha), and each fixed patch
// vertex is pinned where it is. C_by_row: rows.C in row-major order.
EdgeRows patch_rows(const EdgeRows& rows, const Eigen::SparseMatrix<double, Eigen::RowMajor>& C_by_row,
                    const Patch& patch, const Eigen::VectorXd& alpha, const MatX2d& uv) {
  const Eigen::SparseMatrix<double>& C = rows.C;
  const int n = static_cast<int>(uv.rows()), nl = static_cast<int>(patch.vertex.size());
  std::unordered_map<int, int> row_of;  // island row -> patch row
  std::vector<int> kept;
  for (int l = 0; l < nl; ++l) {
    if (!patch.free[l]) continue;
    for (int axis = 0; axis < 2; ++axis)
      for (Eigen::SparseMatrix<double>::InnerIterator it(C, axis * n + patch.vertex[l]); it; ++it)
        if (row_of.emplace(static_cast<int>(it.row()), 0).second) kept.push_back(static_cast<int>(it.row()));
  }
  std::sort(kept.begin(), kept.end());
  EdgeRows out;
  for (int r : kept) {
    row_of[r] = static_cast<int>(out.owner.size());
    out.owner.push_back(rows.owner[r]);
  }
  std::unordered_map<int, int> scale_of;  // island scale -> patch scale, -1 held
  for (int r : kept)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(C_by_row, r); it; ++it) {
      const int a = static_cast<int>(it.col()) - 2 * n;
      if (a < 0 || scale_of.count(a)) continue;
      bool all_kept = true;
      for (Eigen::SparseMatrix<double>::InnerIterator jt(C, 2 * n + a); jt; ++jt)
        all_kept = all_kept && row_of.count(static_cast<int>(jt.row()));
      scale_of[a] = all_kept ? out.scales++ : -1;
    }
  std::vector<double> d(kept.size());
  std::vector<Eigen::Triplet<double>> triplets;
  for (int r : kept) {
    const int pr = row_of[r];
    d[pr] = rows.d(r);
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(C_by_row, r); it; ++it) {
      const int c = static_cast<int>(it.col());
      if (c >= 2 * n) {
        const int a = scale_of[c - 2 * n];
        if (a >= 0) triplets.emplace_back(pr, 2 * nl + a, it.value());
        else d[pr] -= it.value() * alpha(c - 2 * n);
        continue;
      }
      const int v = c % n, axis = c / n;
      const auto l = patch.local.find(v);
      if (l != patch.local.end()) triplets.emplace_back(pr, axis * nl + l->second, it.value());
      else d[pr] -= it.value() * uv(v, axis);  // (a row's vertices are all in the patch)
    }
  }
  for (int l = 0; l < nl; ++l) {
    if (patch.free[l]) continue;
    for (int axis = 0; axis < 2; ++axis) {
      triplets.emplace_back(static_cast<int>(d.size()), axis * nl + l, 1.0);
      d.push_back(uv(patch.vertex[l], axis));
      out.owner.push_back(-1);
    }
  }
  out.C.resize(static_cast<Eigen::Index>(d.size()), 2 * nl + out.scales);
  out.C.setFromTriplets(triplets.begin(), triplets.end());
  out.d = Eigen::Map<Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  return out;
}

// Positive with room to spare. The add-on stores UVs as float32 (6e-8
// relative steps); untangling only to a positive area, a needle (the
// catalogue's BI-05d, relative height 1e-9) came out with 1e-12 of the
// island's area and flipped when rounded, and so did a 179.9-degree sliver
// on mannequin-devil. An area above kMargin x its longest edge x the
// island's diagonal survives the rounding.
constexpr double kMargin = 1e-7;
bool clearly_positive(const TriMesh& mesh, const MatX2d& uv, int f, double diagonal) {
  auto fv = mesh.cfv_iter(mesh.face_handle(f));
  const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
  const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(c) - uv.row(a), e3 = e2 - e1;
  const double longest = std::max({e1.norm(), e2.norm(), e3.norm()});
  return 0.5 * (e1.x() * e2.y() - e1.y() * e2.x()) > kMargin * longest * diagonal;
}

// The untangling's target for each patch face: the Jacobian determinant
// (UV area / 3D area) at which clearly_positive holds for a UV triangle of
// its 3D shape.
std::vector<double> least_determinants(const TriMesh& mesh, const Patch& patch, double diagonal) {
  std::vector<double> out(patch.face.size());
  for (size_t k = 0; k < patch.face.size(); ++k) {
    double longest = 0;
    for (auto h : mesh.fh_range(mesh.face_handle(patch.face[k])))
      longest = std::max(longest, mesh.calc_edge_length(h));
    out[k] = kMargin * longest * diagonal / patch.faces[k].area;
  }
  return out;
}

// The faces of `patch` that touch a free vertex within `rings` edge rings of
// the corners of `faces`, as a patch of it (its vertex and face: indices
// into `patch`; a vertex is free if it is that near and free in `patch`).
Patch sub_patch(const Patch& patch, const std::vector<int>& faces, int rings) {
  const int nl = static_cast<int>(patch.vertex.size());
  std::vector<std::vector<int>> faces_of(nl);
  for (size_t f = 0; f < patch.faces.size(); ++f)
    for (int v : patch.faces[f].v) faces_of[v].push_back(static_cast<int>(f));
  std::vector<char> near(nl, 0);
  std::vector<int> frontier, next;
  for (int f : faces)
    for (int v : patch.faces[f].v)
      if (!near[v]) near[v] = 1, frontier.push_back(v);
  for (int r = 0; r < rings; ++r) {
    next.clear();
    for (int v : frontier)
      for (int f : faces_of[v])
        for (int w : patch.faces[f].v)
          if (!near[w]) near[w] = 1, next.push_back(w);
    frontier.swap(next);
  }
  std::vector<char> taken(patch.faces.size(), 0);
  for (int v = 0; v < nl; ++v)
    if (near[v] && patch.free[v])
      for (int f : faces_of[v]) taken[f] = 1;
  Patch sub;
  for (size_t f = 0; f < patch.faces.size(); ++f) {
    if (!taken[f]) continue;
    FaceGeometry local = patch.faces[f];
    for (int& v : local.v) {
      const auto [it, added] = sub.local.emplace(v, static_cast<int>(sub.vertex.size()));
      if (added) {
        sub.vertex.push_back(v);
        sub.free.push_back(near[v] && patch.free[v]);
      }
      v = it->second;
    }
    sub.faces.push_back(local);
    sub.face.push_back(static_cast<int>(f));
  }
  return sub;
}

// The tail of a patch's untangling: once a full Newton step leaves at most
// a tenth of the faces it started with short (and at least kTailFloor), the
// rest of the patch hardly moves while eps shrinks by 6-10% an iteration
// until the last face comes right (constrained armadillo's largest patch:
// 749 short faces, 30 left after 8 of 40 iterations). Those iterations run
// on the faces within kTailRings of the short ones, from the same eps, for
// up to kTailPatience iterations without progress (kTailIterations in all);
// if that fails, the whole patch goes on from there. CLI, best of 2 over
// the 16 real meshes: step 2 + repair with the constraint sets 8.90 ->
// 8.51 s (armadillo's repair 0.440 -> 0.186 s, diplodocus 0.259 -> 0.145
// s), without them 2.24 -> 2.15 s (man 0.322 -> 0.269 s), isometric
// distortion within 0.008.
constexpr int kTailFraction = 10;
constexpr int kTailFloor = 4;
constexpr int kTailRings = 4;
constexpr int kTailPatience = 20;
// ... and at most this many iterations in all: the add-on's numbering of
// constrained armadillo left 71 short faces whose sub-patch crept for 69
// iterations and failed; stopped at 40, the whole patch resumed from there
// and finished in 18 (repair 0.41 -> 0.26 s). No benchmark CLI case's
// sub-patch took more than 35.
constexpr int kTailIterations = 40;

// Where a stuck cluster makes the repair give up (StuckCluster::give_up),
// its untangling gives up once this many iterations have unflipped no face
// (instead of the patience's 40). Constrained bunny00's early try: a
// cluster of 964 faces ran 40 iterations for nothing (0.10 s).
constexpr int kStuckPatience = 10;

// Once some of a patch's faces have come right, its untangling gives up
// after this many iterations without a new fewest count of short faces
// (instead of the patience's 40), and the cluster's patch grows.
// Constrained man: its two 4-ring patches got within 187 and 74 short
// faces by their 57th iteration and crept on for 40 more before growing
// (to 8 rings, where both come right). CLI, best of 2 interleaved: repair
// man 0.936 -> 0.794 s, bear 0.073 -> 0.045 s, bear_bis 0.145 -> 0.120 s;
// every other map the same, over the 16 constraint sets and 94 cases
// without constraints.
constexpr int kRightPatience = 20;

// Untangles a patch (as untangle() does), its tail on a sub-patch. The
// result's alpha is the scales' where the tail began: the refinement and
// the caller take the scales from the UVs. `setup`: the whole patch's
// (UntangleSchedule::setup), for the refinement.
UntangleResult untangle_patch(const Patch& patch, const EdgeRows& rows, const MatX2d& start,
                              const std::vector<double>& min_det, int iterations, StuckCluster on_stuck,
                              bool& tail_done, std::shared_ptr<StepSetup>& setup) {
  tail_done = false;
  const int nl = static_cast<int>(patch.vertex.size());
  UntangleSchedule plan;
  plan.stop_at = kTailFloor;
  plan.stop_share = kTailFraction;
  if (on_stuck == StuckCluster::give_up) plan.stuck_patience = kStuckPatience;
  plan.right_patience = kRightPatience;
  UntangleResult u = untangle(patch.faces, nl, rows, start, iterations, &min_det, &plan);
  setup = plan.setup;  // (the later stages on the whole patch go on with it)
  if (!plan.stopped) return u;
  UntangleResult whole = u;  // counts over every stage
  auto go_on = [&whole](const UntangleResult& later) {  // a later stage's map, counted on top
    whole.uv = later.uv;
    whole.alpha = later.alpha;
    whole.success = later.success;
    whole.iterations += later.iterations;
    whole.flipped_best = std::min(whole.flipped_best, later.flipped_best);
    whole.violation = later.violation;
  };
  Patch sub = sub_patch(patch, plan.short_faces, kTailRings);
  if (2 * sub.faces.size() > patch.faces.size() && plan.short_faces.size() > kTailFloor) {
    // The short faces lie too far apart for a sub-patch: the whole patch
    // goes on until at most kTailFloor are short, and they get the tail.
    plan.stop_share = 0;
    plan.stopped = false;
    plan.short_faces.clear();
    plan.stuck_patience = UntangleSchedule{}.stuck_patience;  // (faces came right before the stop)
    u = untangle(patch.faces, nl, rows, u.uv, iterations - whole.iterations, &min_det, &plan);
    go_on(u);
    if (!plan.stopped) return whole;
    sub = sub_patch(patch, plan.short_faces, kTailRings);
  }
  if (2 * sub.faces.size() <= patch.faces.size()) {
    const Eigen::SparseMatrix<double, Eigen::RowMajor> C_by_row = rows.C;
    const EdgeRows sub_rows = patch_rows(rows, C_by_row, sub, u.alpha, u.uv);
    const int ns = static_cast<int>(sub.vertex.size());
    MatX2d sub_start(ns, 2);
    for (int l = 0; l < ns; ++l) sub_start.row(l) = u.uv.row(sub.vertex[l]);
    std::vector<double> sub_min_det(sub.face.size());
    for (size_t k = 0; k < sub.face.size(); ++k) sub_min_det[k] = min_det[sub.face[k]];
    UntangleSchedule tail;
    tail.eps = plan.eps;
    tail.patience = kTailPatience;
    const int tail_iterations = std::min(kTailIterations, iterations - whole.iterations);
    const UntangleResult t =
        untangle(sub.faces, ns, sub_rows, sub_start, tail_iterations, &sub_min_det, &tail);
    whole.iterations += t.iterations;
    // (on success or not, the whole patch goes on from where the tail got to)
    for (int l = 0; l < ns; ++l)
      if (sub.free[l]) whole.uv.row(sub.vertex[l]) = t.uv.row(l);
    std::vector<char> in_sub(patch.faces.size(), 0);
    for (int f : sub.face) in_sub[f] = 1;
    bool all_in = true;
    for (int f : plan.short_faces) all_in = all_in && in_sub[f];
    if (t.success && all_in) {  // the faces outside the sub-patch did not move and were not short
      whole.success = true;
      whole.flipped_best = 0;
      tail_done = true;
      whole.violation = std::max(u.violation, t.violation);
      return whole;
    }
    plan.eps = tail.eps;
  }
  plan.stop_at = plan.stop_share = 0;
  plan.stuck_patience = UntangleSchedule{}.stuck_patience;  // (faces came right before the stop)
  go_on(untangle(patch.faces, nl, rows, whole.uv, iterations - whole.iterations, &min_det, &plan));
  return whole;
}

struct Attempt {
  bool repaired = false;  // uv holds the repaired patch
  bool stuck = false;     // the untangling unflipped no face at all (StuckCluster)
  bool too_large = false;  // the patch is over half the island: not tried
  bool tail = false;       // its last short faces came right on a sub-patch
  bool capped = false;     // its untangling ran out of the iterations it was given, short of success
  int faces = 0;           // in the patch
  int iterations = 0;
};

// What every attempt of one repair shares.
struct RepairInputs {
  const TriMesh& mesh;
  const std::vector<FaceGeometry>& faces;
  const EdgeRows& rows;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> C_by_row;  // rows.C in row-major order
  Eigen::VectorXd alpha;  // the scales of the map as it stands (repair_flips_locally keeps them so)
  const double diagonal;
  const Options& options;
  const size_t largest;  // faces a patch may have: half the island's
  const StuckCluster on_stuck;
  const int yield_after;  // untangling iterations a round gets before it yields (kYieldAfter)
};

// Untangles (in at most `iterations`) and refines one patch; on success
// writes its free vertices into uv.
Attempt repair_patch(const RepairInputs& in, const Patch& patch, MatX2d& uv, int iterations) {
  const TriMesh& mesh = in.mesh;
  const Options& options = in.options;
  const double diagonal = in.diagonal;
  Attempt out;
  const EdgeRows local_rows = patch_rows(in.rows, in.C_by_row, patch, in.alpha, uv);
  const int nl = static_cast<int>(patch.vertex.size());
  MatX2d start(nl, 2);
  for (int l = 0; l < nl; ++l) start.row(l) = uv.row(patch.vertex[l]);
  const std::vector<double> min_det = least_determinants(mesh, patch, diagonal);
  std::shared_ptr<StepSetup> setup;
  const UntangleResult u =
      untangle_patch(patch, local_rows, start, min_det, iterations, in.on_stuck, out.tail, setup);
  out.iterations += u.iterations;
  out.stuck = !u.success && u.flipped_best >= u.flipped_start;
  out.capped = !u.success && u.iterations >= iterations;
  if (!u.success) return out;
  const RefineResult r =
      refine_flip_free(patch.faces, nl, local_rows, u.uv, std::min(kPatchRefineIterations, options.refine_iterations),
                       options.refine_tolerance, setup);
  out.iterations += r.iterations;
  // the refined patch if it is better and keeps the margin, else the untangled one
  const bool refined = r.success && r.energy_end <= r.energy_start;
  for (const MatX2d* local_uv : {refined ? &r.uv : nullptr, &u.uv}) {
    if (!local_uv) continue;
    for (int l = 0; l < nl; ++l)
      if (patch.free[l]) uv.row(patch.vertex[l]) = local_uv->row(l);
    bool clear = true;
    for (int f : patch.face) clear = clear && clearly_positive(mesh, uv, f, diagonal);
    if (clear) {
      out.repaired = true;
      return out;
    }
  }
  for (int l = 0; l < nl; ++l) uv.row(patch.vertex[l]) = start.row(l);
  return out;
}


Attempt attempt_cluster(const RepairInputs& in, const Clusters& clusters, int c, MatX2d& uv,
                        int iterations) {
  const Patch patch = make_patch(in.faces, clusters, c);
  Attempt a;
  if (patch.faces.size() > in.largest) {
    a.too_large = true;
    return a;
  }
  a = repair_patch(in, patch, uv, iterations);
  a.faces = static_cast<int>(patch.faces.size());
  return a;
}

// One round: every cluster of the pending flipped faces at `rings`.
struct Round {
  int rings = 0;
  Clusters clusters;
  std::vector<Attempt> attempts;
  std::optional<MatX2d> uv;  // the map its attempts wrote into, if not the repair's own
};

Round make_round(const RepairInputs& in, const std::vector<int>& pending, int rings) {
  Round r;
  r.rings = rings;
  r.clusters = split_clusters(in.faces, free_vertices(in.mesh, pending, rings), pending);
  r.attempts.resize(r.clusters.faces.size());
  return r;
}

// Clusters in parallel where the island has the threads (cancel.h): their
// patches share no face and no free vertex, so each writes only its own
// rows of uv and reads none that another writes.
void run_round(const RepairInputs& in, Round& round, int threads, MatX2d& uv) {
  const int count = static_cast<int>(round.attempts.size());
  const std::vector<int> order = largest_first(count, [&](int c) { return round.clusters.faces[c].size(); });
  const int used = thread_count(count, threads);
  const BlasThreads blas(used > 1 ? 1 : 0);
  parallel_for(order, used, [&](int c) {
    round.attempts[c] = attempt_cluster(in, round.clusters, c, uv, in.options.untangle_iterations);
  });
}

bool failed_but_may_grow(const RepairInputs& in, const Attempt& a) {
  return !a.repaired && !a.too_large && (!a.stuck || in.on_stuck == StuckCluster::grow);
}

// A round of one cluster leaves a thread idle, and when it fails the next
// round is that cluster at twice the rings (bunny00: 616 flipped faces
// fail at 2 rings after 48 Newton steps, then succeed at 4). So the next
// round runs beside it (on one thread, after it), on a copy of the map,
// and is abandoned as soon as this one no longer needs it. This round's
// untangling first gets yield_after iterations: if it has not come right
// by then, the next round's repair is taken if it succeeds (bunny00: at 4
// rings in 29 steps), else this round runs again in full. The result
// depends only on the two untanglings, not on the threads. Returns the
// next round if it is needed.
std::optional<Round> run_round_and_next(const RepairInputs& in, Round& round,
                                        const std::vector<int>& pending, int threads, MatX2d& uv) {
  Round next = make_round(in, pending, 2 * round.rings);
  if (next.attempts.size() != 1) {
    run_round(in, round, 1, uv);
    return std::nullopt;
  }
  next.uv = uv;
  const int full = in.options.untangle_iterations;
  // A round that ran out of its first iterations may yield to the next one.
  auto may_yield = [&](const Attempt& a) { return a.capped && full > in.yield_after; };
  const BlasThreads blas(1);
  // (on one thread the two in turn: the same map)
  const bool next_done = run_with_ahead(
      threads, in.options,
      [&] {
        round.attempts[0] = attempt_cluster(in, round.clusters, 0, uv, std::min(in.yield_after, full));
        const Attempt& a = round.attempts[0];
        return may_yield(a) || failed_but_may_grow(in, a);
      },
      [&] { next.attempts[0] = attempt_cluster(in, next.clusters, 0, *next.uv, full); });
  if (may_yield(round.attempts[0])) {
    if (next_done && next.attempts[0].repaired) {
      round.attempts[0].capped = false;  // (this round failed: the next one has it)
      return next;
    }
    const int tried = round.attempts[0].iterations;
    round.attempts[0] = attempt_cluster(in, round.clusters, 0, uv, full);
    round.attempts[0].iterations += tried;
  }
  if (!failed_but_may_grow(in, round.attempts[0]) || !next_done) return std::nullopt;
  return next;
}

}  // namespace

LocalRepair repair_flips_locally(const TriMesh& mesh, const std::vector<FaceGeometry>& island_faces,
                                 const EdgeRows& rows, const Options& options, MatX2d& uv,
                                 std::vector<int>& flipped, StuckCluster on_stuck, int yield_after) {
  LocalRepair out;
  if (flipped.empty() || options.untangle_iterations <= 0) return out;
  Eigen::VectorXd alpha;
  std::optional<RowProjector> projector;
  if (rows.scales) {
    projector.emplace(rows);
    if (!projector->ok()) return out;
    const Eigen::VectorXd x = projector->with_alpha(uv);
    alpha = x.tail(rows.scales);
    // a constrained edge turned back is not a local defect
    if (!(projector->violation(x) < 1e-9) || !(alpha.array() > 0).all()) return out;
  }
  RepairInputs in{mesh, island_faces, rows, rows.C, std::move(alpha),
                  (uv.colwise().maxCoeff() - uv.colwise().minCoeff()).norm(), options,
                  island_faces.size() / 2, on_stuck, yield_after};
  std::vector<int> pending = flipped;  // flipped faces of the clusters not yet repaired
  auto give_up = [&] {  // the clusters repaired so far stay
    flipped = flipped_faces(mesh, uv);
    return out;
  };
  const int threads = island_threads_now();  // (its own, and the islands' idle workers)
  std::optional<Round> ahead;  // the next round, already run
  for (int rings = 2, next = 4; !pending.empty(); rings = next, next = 2 * rings) {
    Round round;
    if (ahead) {
      round = std::move(*ahead);
      ahead.reset();
    } else {
      round = make_round(in, pending, rings);
      if (round.attempts.size() == 1) ahead = run_round_and_next(in, round, pending, threads, uv);
      else run_round(in, round, threads, uv);
    }
    if (round.uv && round.attempts[0].repaired) uv = std::move(*round.uv);
    std::vector<int> failed;
    bool stuck = false, changed = false;
    for (size_t c = 0; c < round.attempts.size(); ++c) {
      const Attempt& a = round.attempts[c];
      changed = changed || a.repaired;
      if (a.too_large) return give_up();  // the whole-island stage does better
      if (c == 0) out.sizes.push_back(rings);
      out.faces = std::max(out.faces, a.faces);
      out.iterations += a.iterations;
      out.tails += a.tail;
      stuck = stuck || a.stuck;
      if (failed_but_may_grow(in, a))
        failed.insert(failed.end(), round.clusters.flipped[c].begin(), round.clusters.flipped[c].end());
    }
    // no face came right: the rows hold a cluster at this size, and the
    // caller would rather go on another way (StuckCluster) than have the
    // other clusters grown for a repair that fails anyway
    if (stuck && on_stuck == StuckCluster::give_up) return give_up();
    // Else a size that holds a cluster stuck holds it one size up as well,
    // as a rule: the clusters skip that size (unless it already ran ahead).
    // Constrained man: its two 490-face clusters failed at 4 rings after 77
    // and 40 iterations (one stuck at 2 and 4) and came right at 8; CLI best
    // of 3: repair 0.76 -> 0.46 s, the same map. On the other 15 constraint
    // sets and the 94 cases no cluster the repair grows gets stuck.
    if (stuck && !ahead) next = 4 * rings;
    // A patch that kept every row of a scale was free to change it; a later
    // patch that keeps only some of those rows holds the scale, at its new
    // value. (At the value the repair began with, a grown patch moved its
    // part of a circle back to the old size: with two pins, one of
    // cylinder_locally_refined's circles came out 0.063 of its radius off.)
    if (projector && changed) in.alpha = projector->with_alpha(uv).tail(rows.scales);
    pending.swap(failed);
  }
  flipped.clear();
  out.success = true;
  return out;
}

}  // namespace cuv
