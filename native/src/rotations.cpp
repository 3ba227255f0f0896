#include "cuv/rotations.h"

#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "cuv/errors.h"
#include "cuv/fan_walk.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/sparse_qr.h"
#include "cuv/rotation_conflicts.h"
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
  sys.mesh = &mesh;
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

  std::vector<Row> rows, replaced;
  for (size_t l = 0; l < topology.loops.size(); ++l) {
    if (static_cast<int>(l) == topology.outer_loop) continue;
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
    if (constraints && constraints->hole_replaced[l]) {
      replaced.push_back(std::move(row));
      continue;
    }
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
  triplets.clear();
  sys.replaced_holes_rhs.resize(static_cast<Eigen::Index>(replaced.size()));
  for (size_t r = 0; r < replaced.size(); ++r) {
    for (const auto& [col, c] : replaced[r].coeff) triplets.emplace_back(static_cast<int>(r), col, c);
    sys.replaced_holes_rhs(static_cast<Eigen::Index>(r)) = replaced[r].rhs;
  }
  sys.replaced_holes.resize(static_cast<Eigen::Index>(replaced.size()), n_unknowns);
  sys.replaced_holes.setFromTriplets(triplets.begin(), triplets.end());
  sys.replaced_holes.prune(0.0);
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
