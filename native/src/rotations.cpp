#include "cuv/rotations.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "cuv/errors.h"
#include "cuv/fan_walk.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/sparse_qr.h"
#include "cuv/timer.h"

namespace cuv {
namespace {

using Halfedge = TriMesh::HalfedgeHandle;

// One row under construction: (unknown, coefficient) terms, an unknown may
// repeat (setFromTriplets sums them), and a right-hand side.
struct Row {
  std::vector<std::pair<int, double>> coeff;
  double rhs = 0;
};

// add(column, sign) for each crossed edge that has an unknown.
template <typename Add>
void for_each_crossing(const TriMesh& mesh, const std::vector<int>& unknown,
                       const std::vector<Halfedge>& crossed, Add add) {
  for (Halfedge x : crossed) {
    const int col = unknown[mesh.edge_handle(x).idx()];
    if (col >= 0) add(col, crossing_sign(mesh, x));
  }
}

void add_crossings(const TriMesh& mesh, const std::vector<int>& unknown,
                   const std::vector<Halfedge>& crossed, Row& row) {
  for_each_crossing(mesh, unknown, crossed, [&](int col, double sign) { row.coeff.emplace_back(col, sign); });
}

// Whether the row's terms cancel out (a path crossing an edge both ways).
bool all_cancel(const Row& row) {
  std::map<int, double> sum;
  for (const auto& [col, c] : row.coeff) sum[col] += c;
  for (const auto& [col, c] : sum)
    if (c != 0) return false;
  return true;
}

// A constraint row with no free rotation left must already hold: the
// error if it does not.
std::optional<InputError> fixed_row_error(const AngleRow& c, double miss) {
  if (std::abs(miss) < 1e-9) return std::nullopt;
  const double deg = 180 / M_PI;
  return InputError(c.owner_name + ": the angle " + c.where +
                   " cannot change: no free rotation is left there (it misses by " +
                   std::to_string(std::abs(miss) * deg) + " degrees); refine the mesh or relax it");
}

// Whether the rows of A w = b kept by `keep` can all hold.
bool consistent(const RotationSystem& sys, const std::vector<char>& keep, const std::string& where) {
  std::vector<Eigen::Triplet<double>> select;
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) select.emplace_back(static_cast<int>(select.size()), static_cast<int>(i), 1.0);
  Eigen::SparseMatrix<double> S(static_cast<Eigen::Index>(select.size()), sys.A.rows());
  S.setFromTriplets(select.begin(), select.end());
  const Eigen::SparseMatrix<double> A = S * sys.A;
  const Eigen::VectorXd b = S * sys.b;
  const Eigen::VectorXd x = min_norm_solve(A, b, "conflict diagnosis of " + where);
  return (A * x - b).cwiseAbs().maxCoeff() < 1e-8;
}

// At most this many conflicts are named per island and solve: each costs
// solves of the island's rows, and on b9_mesh with its sharp lines aligned
// to U / V a scan for all of 4000 took minutes. The add-on solves again.
constexpr size_t kMostConflicts = 16;

// The constraints (by index) whose rows, with the vertex and hole rows, hold.
using Holds = std::function<bool(const std::set<int>&)>;

// Junker's QuickXplain: a least subset of `candidates` that cannot hold
// with `background` (the constraints the conflict surely includes), in
// O(m log(n / m)) checks for m of n. `added`: whether the caller grew
// `background` since it last held.
std::vector<int> least_conflict(const Holds& holds, const std::set<int>& background, bool added,
                                const std::vector<int>& candidates) {
  if (added && !holds(background)) return {};
  if (candidates.size() == 1) return candidates;
  const auto half = candidates.begin() + static_cast<std::ptrdiff_t>(candidates.size() / 2);
  const std::vector<int> first(candidates.begin(), half), second(half, candidates.end());
  std::set<int> with_first = background;
  with_first.insert(first.begin(), first.end());
  std::vector<int> out = least_conflict(holds, with_first, true, second);
  std::set<int> with_out = background;
  with_out.insert(out.begin(), out.end());
  const std::vector<int> from_first = least_conflict(holds, with_out, !out.empty(), first);
  out.insert(out.begin(), from_first.begin(), from_first.end());
  return out;
}

// The smallest prefix of constraints (in index order) that cannot hold
// gives the culprit k, found by bisection (a prefix that cannot hold stays
// so as it grows); a least set of the earlier ones that k cannot hold with
// (least_conflict) makes its group, which ends with k. The scan then goes
// on without k, so that one failed solve names every such conflict, up to
// kMostConflicts, and stops once the rest can all hold.
std::vector<std::vector<int>> conflicting_constraints(const RotationSystem& sys, const std::string& where) {
  std::set<int> owner_set(sys.row_owner.begin(), sys.row_owner.end());
  owner_set.erase(-1);
  const std::vector<int> owners(owner_set.begin(), owner_set.end());
  const Holds holds = [&](const std::set<int>& chosen) {
    std::vector<char> keep(sys.row_owner.size());
    for (size_t i = 0; i < keep.size(); ++i)
      keep[i] = sys.row_owner[i] < 0 || chosen.count(sys.row_owner[i]);
    return consistent(sys, keep, where);
  };
  // kept: those before `next` that hold together; the culprits are left out
  auto with_next = [&](const std::set<int>& kept, size_t next, size_t count) {
    std::set<int> chosen = kept;
    chosen.insert(owners.begin() + static_cast<std::ptrdiff_t>(next),
                  owners.begin() + static_cast<std::ptrdiff_t>(next + count));
    return chosen;
  };
  std::vector<std::vector<int>> groups;
  std::set<int> kept;
  size_t next = 0;
  while (next < owners.size() && groups.size() < kMostConflicts &&
         !holds(with_next(kept, next, owners.size() - next))) {
    size_t lo = 1, hi = owners.size() - next;  // the fewest of the rest that fail with kept
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (holds(with_next(kept, next, mid))) lo = mid + 1;
      else hi = mid;
    }
    const int k = owners[next + lo - 1];
    kept = with_next(kept, next, lo - 1);
    std::vector<int> group;
    if (holds({k})) group = least_conflict(holds, {k}, false, std::vector<int>(kept.begin(), kept.end()));
    group.push_back(k);
    groups.push_back(std::move(group));
    next += lo;
  }
  return groups;
}

}  // namespace

std::string RotationSystem::row_name(Eigen::Index row) const {
  const auto vertices = static_cast<Eigen::Index>(vertex_rows.size());
  if (row < vertices) {
    const int v = vertex_rows[row];
    return "vertex " + std::to_string(source_vertex ? (*source_vertex)[v] : v);
  }
  return other_row_names[static_cast<size_t>(row - vertices)];
}

double crossing_sign(const TriMesh& mesh, TriMesh::HalfedgeHandle h) {
  return mesh.halfedge_handle(mesh.edge_handle(h), 0) == h ? 1.0 : -1.0;
}

RotationSystem build_rotation_system(const TriMesh& mesh, const LocalFrames& frames,
                                     const Topology& topology,
                                     const IslandConstraints* constraints) {
  RotationSystem sys;
  sys.unknown_of_edge.assign(mesh.n_edges(), -1);
  int n_unknowns = 0;
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e) && !(constraints && constraints->zero_edge[e.idx()] >= 0))
      sys.unknown_of_edge[e.idx()] = n_unknowns++;

  // Vertex rows straight into the triplets (one per island vertex: no row
  // object each); the few hole and constraint rows below go through Row.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(6 * mesh.n_vertices());
  std::vector<double> rhs;
  rhs.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    const ArcWalk walk = walk_arc(mesh, frames, mesh.halfedge_handle(v), Halfedge());
    const int r = static_cast<int>(rhs.size());
    for_each_crossing(mesh, sys.unknown_of_edge, walk.crossed,
                      [&](int col, double sign) { triplets.emplace_back(r, col, sign); });
    rhs.push_back(2 * M_PI - walk.angle_sum);
    sys.vertex_rows.push_back(v.idx());
    sys.row_owner.push_back(-1);
  }

  std::vector<Row> rows;
  for (size_t l = 0; l < topology.loops.size(); ++l) {
    if (static_cast<int>(l) == topology.outer_loop) continue;
    if (constraints && constraints->hole_replaced[l]) continue;
    Row row;
    double angle_sum = 0;
    for (Halfedge hb : topology.loops[l]) {
      // hb runs along the hole into its to_vertex; the surface starts at opposite(hb).
      const ArcWalk walk = walk_arc(mesh, frames, mesh.opposite_halfedge_handle(hb), Halfedge());
      add_crossings(mesh, sys.unknown_of_edge, walk.crossed, row);
      angle_sum += walk.angle_sum;
    }
    const double n = static_cast<double>(topology.loops[l].size());
    row.rhs = (n + 2) * M_PI - angle_sum;  // sum (pi - theta_v) = -2 pi
    rows.push_back(std::move(row));
    sys.other_row_names.push_back("hole " + std::to_string(l));
    sys.row_owner.push_back(-1);
  }
  if (constraints) {
    std::vector<InputError> fixed_row_errors;  // every one at once (errors.h)
    for (const AngleRow& c : constraints->rows) {
      Row row;
      add_crossings(mesh, sys.unknown_of_edge, c.crossed, row);
      row.rhs = c.target - c.fixed_angle;
      if (c.modulus > 0) row.rhs = std::remainder(row.rhs, c.modulus);  // the nearest turn
      if (all_cancel(row)) {
        if (auto error = fixed_row_error(c, row.rhs)) fixed_row_errors.push_back(std::move(*error));
        continue;
      }
      rows.push_back(std::move(row));
      sys.other_row_names.push_back(c.where);
      sys.row_owner.push_back(c.owner);
    }
    throw_together(fixed_row_errors);
  }

  const size_t first = rhs.size();
  for (size_t r = 0; r < rows.size(); ++r) {
    for (const auto& [col, c] : rows[r].coeff) triplets.emplace_back(static_cast<int>(first + r), col, c);
    rhs.push_back(rows[r].rhs);
  }
  sys.b = Eigen::Map<const Eigen::VectorXd>(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  sys.A.resize(static_cast<Eigen::Index>(rhs.size()), n_unknowns);
  sys.A.setFromTriplets(triplets.begin(), triplets.end());
  sys.A.prune(0.0);  // terms that cancelled (a path crossing an edge both ways)
  return sys;
}

namespace {

// The rows in vertex_order's order of their vertices, then the others
// (holes, constraints, vertices it leaves out) as they come.
std::vector<int> row_order(const RotationSystem& sys, const std::vector<int>& vertex_order) {
  const int rows = static_cast<int>(sys.A.rows());
  std::vector<int> row_of_vertex;  // -1: no vertex row
  for (int r = 0; r < static_cast<int>(sys.vertex_rows.size()); ++r) {
    const int v = sys.vertex_rows[r];
    if (v >= static_cast<int>(row_of_vertex.size())) row_of_vertex.resize(v + 1, -1);
    row_of_vertex[v] = r;
  }
  std::vector<char> placed(rows, 0);
  std::vector<int> order;
  order.reserve(rows);
  for (int v : vertex_order) {
    const int r = v < static_cast<int>(row_of_vertex.size()) ? row_of_vertex[v] : -1;
    if (r >= 0) order.push_back(r), placed[r] = 1;
  }
  for (int r = 0; r < rows; ++r)
    if (!placed[r]) order.push_back(r);
  return order;
}

// Step 1 by the normal equations: w = A^T y with (A A^T) y = b, the same
// minimum-norm solution as SPQR's when A has full row rank, for about a
// third of the time. Returns false (and leaves x alone) when CHOLMOD finds
// A A^T not positive definite (dependent rows) or the residual is not at
// round-off even after one step of refinement: SPQR then decides.
bool solve_by_normal_equations(const RotationSystem& sys, const std::string& where,
                               const std::vector<int>& vertex_order, Eigen::VectorXd& x,
                               RotationSolveInfo& info) {
  if (sys.A.rows() > sys.A.cols()) return false;  // more rows than unknowns: dependent
  SparseCholesky normal("step 1 of " + where, SparseCholesky::Kind::NormalEquations);
  if (!vertex_order.empty()) normal.use_order(row_order(sys, vertex_order));
  struct Record {  // CHOLMOD's times into info, however this returns
    const SparseCholesky& c;
    RotationSolveInfo& info;
    ~Record() {
      info.analyse += c.stats().analyse;
      info.factorize += c.stats().factorize;
      info.solve += c.stats().solve;
    }
  } record{normal, info};
  if (!normal.try_factorize(sys.A)) return false;
  if (!(normal.rcond() > 1e-14)) return false;
  Eigen::VectorXd y = normal.solve(sys.b);
  Eigen::VectorXd w = sys.A.transpose() * y;
  const double scale = 1 + sys.b.cwiseAbs().maxCoeff();
  for (int refinement = 0;; ++refinement) {
    const Eigen::VectorXd r = sys.b - sys.A * w;
    const double residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(residual)) return false;
    if (residual < 1e-12 * scale) break;
    if (refinement == 2) {
      if (residual < 1e-10 * scale) break;
      return false;
    }
    w += sys.A.transpose() * normal.solve(r);
  }
  x = std::move(w);
  return true;
}

}  // namespace

std::vector<double> solve_rotations(const RotationSystem& sys, const std::string& where,
                                    RotationSolveInfo* info, const std::vector<int>& vertex_order) {
  std::vector<double> w(sys.unknown_of_edge.size(), 0.0);
  if (sys.A.rows() == 0) return w;
  RotationSolveInfo local;
  RotationSolveInfo& how = info ? *info : local;
  Eigen::VectorXd x;
  const bool normal = solve_by_normal_equations(sys, where, vertex_order, x, how);
  if (!normal) {
    const auto start = std::chrono::steady_clock::now();
    x = min_norm_solve(sys.A, sys.b, "step 1 of " + where);
    how.spqr += seconds_since(start);
  }
  how.method = normal ? "normal equations" : "spqr";
  const Eigen::VectorXd r = sys.A * x - sys.b;
  Eigen::Index worst = 0;
  const double residual = r.cwiseAbs().maxCoeff(&worst);
  if (!(residual < 1e-8)) {
    std::vector<InputError> conflicts;
    for (const std::vector<int>& owners : conflicting_constraints(sys, where))
      conflicts.emplace_back("constraints " + index_list(owners) + " conflict: their angles cannot all hold together");
    throw_together(conflicts);
    throw SolverError("step 1 of " + where + ": the rotation rows cannot all hold (" +
                      sys.row_name(worst) + " misses by " + std::to_string(residual) + " rad)");
  }
  for (size_t e = 0; e < w.size(); ++e)
    if (sys.unknown_of_edge[e] >= 0) w[e] = x(sys.unknown_of_edge[e]);
  return w;
}

}  // namespace cuv
