#include "cuv/rotation_conflicts.h"

#include <cmath>
#include <functional>
#include <optional>
#include <set>

#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/sparse_qr.h"
#include "cuv/union_find.h"

namespace cuv {
namespace {

// The rows of `rows` that `keep` picks.
std::pair<Eigen::SparseMatrix<double>, Eigen::VectorXd> picked(const OwnedRows& rows, const std::vector<char>& keep) {
  std::vector<Eigen::Triplet<double>> select;
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) select.emplace_back(static_cast<int>(select.size()), static_cast<int>(i), 1.0);
  Eigen::SparseMatrix<double> S(static_cast<Eigen::Index>(select.size()), rows.A.rows());
  S.setFromTriplets(select.begin(), select.end());
  return {S * rows.A, S * rows.b};
}

// Whether the rows with owner -1 or in `chosen` can all hold.
bool consistent(const OwnedRows& rows, const std::set<int>& chosen, const std::string& where) {
  std::vector<char> keep(rows.owner.size());
  for (size_t i = 0; i < keep.size(); ++i) keep[i] = rows.owner[i] < 0 || chosen.count(rows.owner[i]);
  const auto [A, b] = picked(rows, keep);
  if (A.rows() == 0) return true;
  const Eigen::VectorXd x = min_norm_solve(A, b, "conflict diagnosis of " + where);
  return (A * x - b).cwiseAbs().maxCoeff() < 1e-8;
}

// One solution of the vertex and hole rows (A0 w = b0), by the normal
// equations; none when those rows are dependent or it misses.
std::optional<Eigen::VectorXd> base_solution(const Eigen::SparseMatrix<double>& A0, const Eigen::VectorXd& b0,
                                             const std::string& where) {
  if (A0.rows() == 0) return Eigen::VectorXd::Zero(A0.cols());
  if (A0.rows() > A0.cols()) return std::nullopt;
  SparseCholesky normal("conflict diagnosis of " + where, SparseCholesky::Kind::NormalEquations);
  if (!normal.try_factorize(A0) || !(normal.rcond() > 1e-14)) return std::nullopt;
  Eigen::VectorXd w = A0.transpose() * normal.solve(b0);
  w += A0.transpose() * normal.solve(b0 - A0 * w);  // one step of refinement
  if (!((A0 * w - b0).cwiseAbs().maxCoeff() < 1e-10 * (1 + b0.cwiseAbs().maxCoeff()))) return std::nullopt;
  return w;
}

// The island's rows with the rows of the holes that a closed chain took
// (RotationSystem::replaced_holes) among the vertex and hole rows.
OwnedRows diagnosed_rows(const RotationSystem& sys) {
  const Eigen::Index n = sys.A.rows(), holes = sys.replaced_holes.rows();
  OwnedRows out;
  out.A.resize(n + holes, sys.A.cols());
  std::vector<Eigen::Triplet<double>> terms;
  terms.reserve(static_cast<size_t>(sys.A.nonZeros() + sys.replaced_holes.nonZeros()));
  for (const auto* part : {&sys.A, &sys.replaced_holes})
    for (int k = 0; k < part->outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*part, k); it; ++it)
        terms.emplace_back(static_cast<int>(it.row() + (part == &sys.A ? 0 : n)), k, it.value());
  out.A.setFromTriplets(terms.begin(), terms.end());
  out.b.resize(n + holes);
  out.b << sys.b, sys.replaced_holes_rhs;
  out.owner = sys.row_owner;
  out.owner.resize(static_cast<size_t>(n + holes), -1);
  return out;
}

// A's columns that hold a term, in order (the turns no row reaches need
// no place in its QR).
Eigen::SparseMatrix<double> without_empty_columns(const Eigen::SparseMatrix<double>& A) {
  std::vector<Eigen::Triplet<double>> terms;
  int kept = 0;
  for (int k = 0; k < A.outerSize(); ++k) {
    Eigen::SparseMatrix<double>::InnerIterator it(A, k);
    if (!it) continue;
    for (; it; ++it) terms.emplace_back(static_cast<int>(it.row()), kept, it.value());
    ++kept;
  }
  Eigen::SparseMatrix<double> out(A.rows(), kept);
  out.setFromTriplets(terms.begin(), terms.end());
  return out;
}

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

// The smallest prefix of `owners` (in index order) that cannot hold gives
// the culprit k, found by bisection (a prefix that cannot hold stays so as
// it grows); a least set of the earlier ones that k cannot hold with
// (least_conflict) makes its group, which ends with k.
std::vector<std::vector<int>> scan(const Holds& holds, const std::vector<int>& owners) {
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

// constraint_rows_on_turns, from `all` = diagnosed_rows(sys).
std::optional<OwnedRows> rows_on_turns(const RotationSystem& sys, const OwnedRows& all, const std::string& where) {
  if (!sys.mesh) return std::nullopt;
  const TriMesh& mesh = *sys.mesh;
  std::vector<char> is_base(all.owner.size()), is_constraint(all.owner.size());
  for (size_t i = 0; i < is_base.size(); ++i) is_constraint[i] = !(is_base[i] = all.owner[i] < 0);
  const auto [A0, b0] = picked(all, is_base);

  UnionFind joined(static_cast<int>(mesh.n_faces()));
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e) && sys.unknown_of_edge[e.idx()] < 0)
      joined.unite(mesh.face_handle(mesh.halfedge_handle(e, 0)).idx(), mesh.face_handle(mesh.halfedge_handle(e, 1)).idx());
  std::vector<int> cluster(mesh.n_faces(), -1);
  int clusters = 0;
  for (int f = 0; f < static_cast<int>(mesh.n_faces()); ++f)
    if (cluster[joined.find(f)] < 0) cluster[joined.find(f)] = clusters++;
  if (A0.cols() - A0.rows() != clusters - 1) return std::nullopt;

  std::vector<Eigen::Triplet<double>> terms;
  for (auto e : mesh.edges()) {
    const int col = sys.unknown_of_edge[e.idx()];
    if (col < 0) continue;
    terms.emplace_back(col, cluster[joined.find(mesh.face_handle(mesh.halfedge_handle(e, 1)).idx())], 1.0);
    terms.emplace_back(col, cluster[joined.find(mesh.face_handle(mesh.halfedge_handle(e, 0)).idx())], -1.0);
  }
  Eigen::SparseMatrix<double> D(sys.A.cols(), clusters);
  D.setFromTriplets(terms.begin(), terms.end());
  const Eigen::SparseMatrix<double> closes = A0 * D;  // every vertex and hole row keeps D t
  for (int k = 0; k < closes.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(closes, k); it; ++it)
      if (std::abs(it.value()) > 1e-9) return std::nullopt;

  const std::optional<Eigen::VectorXd> w0 = base_solution(A0, b0, where);
  if (!w0) return std::nullopt;
  const auto [C, c] = picked(all, is_constraint);
  OwnedRows out;
  out.A = C * D;
  out.A.prune(0.0);  // the crossings inside a path cancel
  out.A = without_empty_columns(out.A);
  out.b = c - C * *w0;
  for (int owner : all.owner)
    if (owner >= 0) out.owner.push_back(owner);
  return out;
}

}  // namespace

std::optional<OwnedRows> constraint_rows_on_turns(const RotationSystem& sys, const std::string& where) {
  return rows_on_turns(sys, diagnosed_rows(sys), where);
}

std::vector<std::vector<int>> conflicting_constraints(const RotationSystem& sys, const std::string& where) {
  std::set<int> owners(sys.row_owner.begin(), sys.row_owner.end());
  owners.erase(-1);
  const OwnedRows island = diagnosed_rows(sys);
  const std::optional<OwnedRows> reduced = rows_on_turns(sys, island, where);
  const OwnedRows& rows = reduced ? *reduced : island;
  return scan([&](const std::set<int>& chosen) { return consistent(rows, chosen, where); },
              std::vector<int>(owners.begin(), owners.end()));
}

}  // namespace cuv
