#include "cuv/stitch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <set>

#include "cuv/cancel.h"
#include "cuv/edge_rows.h"
#include "cuv/errors.h"
#include "cuv/linalg/pattern.h"
#include "cuv/parallel.h"
#include "cuv/row_conflicts.h"
#include "cuv/timer.h"

namespace cuv {

namespace {

constexpr double kExactTolerance = 1e-13;  // the rows at round-off

// From this many unknowns step 2's system is factorised in two halves on
// two threads (SplitCholesky): each re-weighting iteration refactorises it
// while the island's second thread would otherwise idle. The coupled
// [u; v; alpha] system, CLI, medians of 3 interleaved with the benchmark's
// constraint sets, from 20k unknowns: armadillo 1.23 -> 0.94 s, man 1.60
// -> 1.34 s, mannequin-devil 0.39 -> 0.29 s, diplodocus 0.88 -> 0.66 s,
// bunny00 0.75 -> 0.61 s, the same iterations and flips. Lowered to 14k
// (medians of 7-9) while those islands took several re-weighting
// iterations: lion 0.202 -> 0.169 s, cylinder_locally_refined 0.396 ->
// 0.322 s, lion-head 0.297 -> 0.285 s; at 12k fandisk (13k unknowns, no
// re-weighting) lost 0.069 -> 0.086 s to the split's analysis (METIS's
// separator, two AMD orders) and its dearer solves. The coupled system's
// threshold is back at 20k since (kCoupledSplitFrom, below).
// The one-block system (no rows): its analysis cannot run beside step 1
// (the worker factorises the system whole there; analysed before the first
// solve it lost 3% on man) and is wasted where no re-weighting follows, so
// it runs on the spare thread from the first re-weighting iteration, and
// the factorisations after it take the split. CLI, medians of 5
// interleaved: armadillo 0.295 -> 0.264 s, diplodocus 0.230 -> 0.206 s,
// man 0.251 -> 0.248 s, the same iterations (from 10k instead: the same).
// With rows the Schur complement's A (scale_schur.h) takes the same rule:
// its sides simplicial for W's sparse solves; constrained armadillo's
// re-weighting iterations 22.5 -> 17.6 ms once split, and in the operator
// (medians of 3 interleaved) armadillo 0.92, man 0.94, bunny00 0.84 of the
// time, where the second core had sat idle through re-weighting.
constexpr Eigen::Index kSplitFrom = 14000;
// Whose factorisation takes that split: a fixed re-weighting iteration's,
// the third (from kSplitSecondFrom unknowns the second), which waits for
// the analysis if it is not done. Taken by the first factorisation after
// the analysis happened to finish, the same input came out as different
// maps at different loads: the halves round differently from the whole
// factor, and re-weighting and the repair carry that last-bit difference
// into another map (constrained armadillo: isometric distortion 0.7501 or
// 0.7536 across runs of one binary; diplodocus, bunny00 and man with
// their constraint sets too, about one run in six). Measured beside the
// whole factorisations it runs with (CLI), the analysis took 1.4-2.0 of
// them on armadillo, 1.8-2.5 on diplodocus, 2.0-3.2 on man (17.6k
// unknowns) and 1.1 on bunny00 with its rows (38k), where re-weighting
// stops after two iterations: by the third it is mostly done, where the
// second would wait for most of an iteration below 30k unknowns. CLI,
// medians of 9 interleaved over 8 cases: 0.987 of the time.
constexpr int kSplitTakenAt = 3;
constexpr Eigen::Index kSplitSecondFrom = 30000;
// The coupled system's split is analysed beside step 1, before anyone
// knows whether re-weighting follows, and since the early repair
// (kEarlyFewFlips, injectivity.h) many constrained islands of 15k-20k
// unknowns take no re-weighting iteration or one: there the split's
// analysis (METIS's separator: 14 ms on lion's 15k unknowns, step 1 11
// ms) outlasted what its one or two factorisations saved. CLI, medians
// of 9 interleaved, from 20k instead of 14k: lion 0.085 -> 0.075 s,
// lion-head 0.105 -> 0.096 s, cylinder_locally_refined 0.130 -> 0.127 s
// (ab.py over the 13 meshes of 10k faces or more, plain and constrained,
// renumbered twice, with kSplitFrom at 20k too: 0.99 of the time, lion
// 0.77-0.88 of it; plain man, 17k unknowns and 5 iterations, 0.93-1.04,
// so the one-block system keeps 14k). At 27k (bear, no iteration) the
// coupled split still wins: 1.07 of the time without it.
constexpr Eigen::Index kCoupledSplitFrom = 20000;
// Up to this many free vertices the coupled system is solved through its
// scales' Schur complement (scale_schur.h): one simplicial factor of the
// u block serves both coordinates, W's sparse solves follow the chains,
// and the factor, which does not depend on step 1, is made beside it
// (factorize_ahead). tests/bench/ab.py against the coupled factorisation
// (split in halves from kCoupledSplitFrom unknowns), the 8 constrained
// meshes of 15k faces or more, each also renumbered twice, medians of 2:
// 8.51 -> 7.17 s (mannequin-devil 0.30 -> 0.20 s, armadillo 0.56 -> 0.42
// s, diplodocus 0.43 -> 0.34 s, lion-head 0.105 -> 0.092 s, lion 0.087 ->
// 0.075 s); the 8 smaller ones 0.77 -> 0.62 s (medians of 5); the same
// iterations, flips and distortion. A supernodal factor would need W's
// solves dense (fandisk_large 1.19 times the split's time). The 100k grid
// (50k vertices) 0.67 -> 0.59 s and 210 -> 155 MB; on the 300k grid the
// simplicial factor outlasts step 1 and the split is as fast.
constexpr int kSchurUpTo = 100000;
// ... and with at most this many scales per square root of the free
// vertices: S takes about s^2 times the factor's top separator (~sqrt of
// the vertices) to form, s^3 / 3 to factorise. Short lines on the 100k
// grid (50.6k free vertices), step 2 against the coupled split: 60 scales
// 0.138 -> 0.066 s, 240 0.245 -> 0.144 s, 480 0.219 -> 0.351 s, 1752
// 0.23 -> 5.8 s; on the 10k grid (5.2k) 77 scales 0.027 -> 0.013 s, 154
// 0.019 -> 0.022 s.
constexpr double kSchurScalesPerRoot = 1.5;

}  // namespace

Stitcher::Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta,
                   const IslandConstraints* constraints, bool use_pins, CoupledSolve coupled)
    : mesh_(mesh), frames_(frames), constraints_(constraints), theta_(std::move(theta)), cholesky_("step 2"),
      schur_tried_(coupled == CoupledSolve::whole) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(mesh.n_vertices());
  fixed_uv_ = MatX2d::Zero(n, 2);
  free_index_.assign(n, 0);
  pinned_ = use_pins && constraints && !constraints->pins.empty();
  if (pinned_) {
    for (const PinTarget& p : constraints->pins) free_index_[p.vertex] = -1;
    place_pins();
  } else {
    free_index_[0] = -1;  // gauge: vertex 0 at the origin
  }
  for (int v = 0; v < n; ++v)
    if (free_index_[v] == 0) {
      free_index_[v] = n_free_++;
      free_vertex_.push_back(v);
    }
  if (constraints) build_constraint_rows(*constraints);
  blocks_ = C_.rows() == 0 ? 1 : 2;
  build_pattern();
  stats_.setup = seconds_since(start);
}

// The island's edge rows (edge_rows.h) on the free unknowns: the fixed
// vertices' columns move to the right-hand side.
void Stitcher::build_constraint_rows(const IslandConstraints& constraints) {
  const EdgeRows rows = build_edge_rows(mesh_, frames_, theta_, constraints, false, LineScales::shared);
  const int n = static_cast<int>(mesh_.n_vertices()), a0 = 2 * n_free_;
  n_alpha_ = rows.scales;
  row_owner_ = rows.owner;
  scale_sized_ = rows.sized;
  d_ = rows.d;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(rows.C.nonZeros()));
  for (int c = 0; c < rows.C.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(rows.C, c); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (c >= 2 * n) {
        triplets.emplace_back(row, a0 + c - 2 * n, it.value());
        continue;
      }
      const int vertex = c % n, axis = c / n;
      if (free_index_[vertex] >= 0) triplets.emplace_back(row, axis * n_free_ + free_index_[vertex], it.value());
      else d_(row) -= it.value() * fixed_uv_(vertex, axis);
    }
  }
  C_.resize(rows.C.rows(), a0 + n_alpha_);
  C_.setFromTriplets(triplets.begin(), triplets.end());
}

// The lower triangle's pattern: per block, each free vertex's column holds
// its diagonal and its free neighbours of higher index; then the scale
// unknowns' diagonals, and C^T C's entries merged in. Values start at 0.
void Stitcher::build_pattern() {
  const int n = blocks_ == 1 ? n_free_ : 2 * n_free_ + n_alpha_;
  const Eigen::SparseMatrix<double> CtC = blocks_ == 2 ? lower_ctc() : Eigen::SparseMatrix<double>();
  std::vector<int> outer(n + 1, 0), inner, column;
  inner.reserve(static_cast<size_t>(n) * 4);
  for (int c = 0; c < n; ++c) {
    column.clear();
    column.push_back(c);
    if (c < blocks_ * n_free_) {
      const int block = c / n_free_ * n_free_;
      const auto v = mesh_.vertex_handle(free_vertex_[c - block]);
      for (auto h : mesh_.voh_range(v)) {
        const int j = free_index_[mesh_.to_vertex_handle(h).idx()];
        if (j >= 0 && block + j > c) column.push_back(block + j);
      }
    }
    if (blocks_ == 2)
      for (Eigen::SparseMatrix<double>::InnerIterator it(CtC, c); it; ++it)
        if (it.row() > c) column.push_back(static_cast<int>(it.row()));
    std::sort(column.begin() + 1, column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    inner.insert(inner.end(), column.begin(), column.end());
    outer[c + 1] = static_cast<int>(inner.size());
  }
  M_ = zero_matrix(n, outer, inner);
  if (blocks_ == 2) {
    h_values_.assign(inner.size(), 0.0);
    fill_ctc_values(CtC);
  }
  rhs_ = Eigen::MatrixXd::Zero(n, blocks_ == 1 ? 2 : 1);
  weight_.assign(mesh_.n_faces(), 0.0);
  scale_weight_.assign(n_alpha_, 0.0);
  lambda_ = Eigen::VectorXd::Zero(C_.rows());
}

Eigen::SparseMatrix<double> Stitcher::lower_ctc() {
  Ct_ = C_.transpose();
  return Eigen::SparseMatrix<double>(Ct_ * C_).triangularView<Eigen::Lower>();
}

void Stitcher::fill_ctc_values(const Eigen::SparseMatrix<double>& CtC) {
  ctc_values_.assign(static_cast<size_t>(M_.nonZeros()), 0.0);
  for (int c = 0; c < CtC.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(CtC, c); it; ++it)
      ctc_values_[slot(static_cast<int>(it.row()), c)] += it.value();
}

int Stitcher::slot(int row, int col) const { return entry_position(M_, row, col); }

// delta times face f's share of 1/2 w |u_j - u_i - target|^2 over its three
// halfedges: the weighted cotangent Laplacian (once per block) and its
// right-hand side (rotated frames, fixed vertices moved over).
void Stitcher::add_face(int f, double delta, Terms terms) {
  const bool matrix = terms != Terms::rhs, rhs = terms != Terms::matrix;
  const std::array<int, 3>& corner = face_corner_[f];
  const auto& c = frames_.corner[f];
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  if (rhs) R = Eigen::Rotation2D<double>(theta_[f]).toRotationMatrix();
  double* values = blocks_ == 1 ? M_.valuePtr() : h_values_.data();
  const int* slots = face_slot_.data() + static_cast<size_t>(9 * blocks_) * f;
  for (int k = 0; k < 3; ++k) {
    const int vi = corner[k], vj = corner[(k + 1) % 3];
    const int i = free_index_[vi], j = free_index_[vj];
    const double w = delta * frames_.cot[f][k];
    if (rhs) {
      const Eigen::Vector2d target = R * (c[(k + 1) % 3] - c[k]);
      for (int axis = 0; axis < 2; ++axis) {
        const int col = blocks_ == 1 ? axis : 0;
        const int offset = blocks_ == 1 ? 0 : axis * n_free_;
        if (i >= 0) {
          rhs_(offset + i, col) -= w * target(axis);
          if (j < 0) rhs_(offset + i, col) += w * fixed_uv_(vj, axis);
        }
        if (j >= 0) {
          rhs_(offset + j, col) += w * target(axis);
          if (i < 0) rhs_(offset + j, col) += w * fixed_uv_(vi, axis);
        }
      }
    }
    if (!matrix) continue;
    for (int block = 0; block < blocks_; ++block) {  // one matrix for both coordinates, or a block each
      const int* at = slots + 9 * block + 3 * k;
      if (i >= 0) values[at[0]] += w;
      if (j >= 0) values[at[1]] += w;
      if (i >= 0 && j >= 0) values[at[2]] -= w;
    }
  }
}

// Each face's corners and, per block and halfedge k (corner k to k + 1),
// the slots of its two diagonal entries and its off-diagonal one (-1 where
// a vertex is fixed): add_face's lookups, made once. A column's diagonal
// comes first (build_pattern); each edge's entry is found by one pass over
// the columns, each vertex's rows marked in turn, not by a search per face.
void Stitcher::find_face_slots() {
  if (!face_corner_.empty()) return;
  const int* outer = M_.outerIndexPtr();
  const int* inner = M_.innerIndexPtr();
  const size_t edges = mesh_.n_edges();
  std::vector<int> edge_slot(static_cast<size_t>(blocks_) * edges, -1);  // per block: (max, min)'s slot
  std::vector<int> position(static_cast<size_t>(M_.rows()), -1);  // row -> its slot in the column at hand
  for (int c = 0; c < blocks_ * n_free_; ++c) {
    for (int p = outer[c]; p < outer[c + 1]; ++p) position[inner[p]] = p;
    const int block = c / n_free_, offset = block * n_free_;
    for (auto h : mesh_.voh_range(mesh_.vertex_handle(free_vertex_[c - offset]))) {
      const int j = free_index_[mesh_.to_vertex_handle(h).idx()];
      if (j >= 0 && offset + j > c)
        edge_slot[block * edges + mesh_.edge_handle(h).idx()] = position[offset + j];
    }
  }
  const size_t faces = mesh_.n_faces();
  face_corner_.resize(faces);
  face_slot_.assign(9 * static_cast<size_t>(blocks_) * faces, -1);
  for (auto fh : mesh_.faces()) {
    std::array<int, 3>& corner = face_corner_[fh.idx()];
    std::array<int, 3> edge{};
    auto h = mesh_.halfedge_handle(fh);
    for (int k = 0; k < 3; ++k, h = mesh_.next_halfedge_handle(h)) {
      corner[k] = mesh_.from_vertex_handle(h).idx();
      edge[k] = mesh_.edge_handle(h).idx();
    }
    int* slots = face_slot_.data() + static_cast<size_t>(9 * blocks_) * fh.idx();
    for (int block = 0; block < blocks_; ++block)
      for (int k = 0; k < 3; ++k) {
        const int i = free_index_[corner[k]], j = free_index_[corner[(k + 1) % 3]];
        const int offset = block * n_free_;
        int* at = slots + 9 * block + 3 * k;
        if (i >= 0) at[0] = outer[offset + i];
        if (j >= 0) at[1] = outer[offset + j];
        if (i >= 0 && j >= 0) at[2] = edge_slot[block * edges + edge[k]];
      }
  }
}

StitchStats Stitcher::stats() const {
  StitchStats s = stats_;
  s.cholesky = cholesky_.stats();
  if (split_) {
    s.cholesky.add(split_->stats());
    s.split_separator = split_->separator_size();
  }
  if (schur_) {
    s.cholesky.add(schur_->stats());
    s.split_separator = std::max(s.split_separator, schur_->split_separator());
  }
  return s;
}

bool Stitcher::split_wanted(Eigen::Index rows, Eigen::Index from) {
  const IslandContext* island = current_island();
  return rows >= from && island != nullptr && island->threads > 1;
}

void Stitcher::start_split_analysis(const Eigen::SparseMatrix<double>& pattern, bool simplicial_sides) {
  if (!split_wanted(pattern.rows(), kSplitFrom)) return;
  // (counted from the iteration that starts it, which refactorises whole)
  split_due_in_ = pattern.rows() >= kSplitSecondFrom ? 1 : kSplitTakenAt - 1;
  const IslandContext* island = current_island();
  split_analysis_ = std::async(std::launch::async, [island, simplicial_sides, pattern] {
    const SerialOpenMp serial_openmp;  // per thread (parallel.h)
    const IslandScope scope(*island);
    auto split = std::make_unique<SplitCholesky>("step 2", simplicial_sides);
    try {
      if (split->analyse(pattern)) return split;
    } catch (const MemoryLimitError&) {  // the whole factorisation serves
    }
    return std::unique_ptr<SplitCholesky>();
  });
}

void Stitcher::take_split_when_due() {
  if (!split_analysis_.valid() || split_due_in_-- > 0) return;
  std::unique_ptr<SplitCholesky> split = split_analysis_.get();  // (waits for the analysis)
  if (!split) return;
  if (blocks_ == 1) {
    split_ = std::move(split);
    cholesky_.release();  // (the split's factors take its place in memory)
  } else if (schur_) {  // (gone if S turned out not positive definite: M whole)
    schur_->split_a(std::move(split));
  }
}

bool Stitcher::split_ready() {
  // (the one-block system's split is tried aside, start_split_analysis:
  // marking it tried here would keep a pinned island's from ever starting)
  if (blocks_ == 2 && !split_tried_ && !schur_ready()) {
    split_tried_ = true;
    if (split_wanted(M_.cols(), kCoupledSplitFrom)) {
      split_ = std::make_unique<SplitCholesky>("step 2");
      if (!split_->analyse(M_)) split_.reset();  // no separator: one factorisation
    }
  }
  return split_ != nullptr;
}

bool Stitcher::schur_ready() {
  if (blocks_ == 2 && !schur_tried_) {
    schur_tried_ = true;
    if (n_free_ <= kSchurUpTo && n_alpha_ <= kSchurScalesPerRoot * std::sqrt(double(n_free_))) {
      schur_ = std::make_unique<ScaleSchur>(M_, n_free_, n_alpha_);
      if (!schur_->applies()) schur_.reset();
    }
  }
  return schur_ != nullptr;
}

void Stitcher::factorize_system() {
  schur_current_ = false;
  if (schur_ready()) {
    if (schur_->factorize(M_)) {
      schur_current_ = true;
      return;
    }
    schur_.reset();  // (u and v apart after all, or S not positive definite: whole from here on)
  }
  if (split_ready()) split_->factorize(M_);
  else cholesky_.factorize(M_);
}

Eigen::MatrixXd Stitcher::solve_system(const Eigen::MatrixXd& b) const {
  if (schur_current_) return schur_->solve(b.col(0));
  return split_ ? split_->solve(b) : cholesky_.solve(b);
}

// Face f's matrix terms sum_k c_k d_k d_k^T (d_k = e_{k+1} - e_k, corner
// order) equal D^T G D with x = D u = (u_1 - u_0, u_2 - u_0) and
// G = [[c0 + c1, -c1], [-c1, c1 + c2]], positive definite for any valid
// triangle (c0 c1 + c1 c2 + c2 c0 = 1, local_frames.cpp). With G = R^T R,
// the rows of R D are two vectors r with sum r r^T = the face's terms.
bool Stitcher::face_update_columns(int f, double delta,
                                   std::vector<Eigen::Triplet<double>>& columns,
                                   int& next_column) const {
  const auto& c = frames_.cot[f];
  const double g00 = delta * (c[0] + c[1]), g01 = -delta * c[1], g11 = delta * (c[1] + c[2]);
  if (!(g00 > 0)) return false;
  const double a = std::sqrt(g00), b = g01 / a, rest = g11 - b * b;
  if (!(rest > 0)) return false;
  const double d = std::sqrt(rest);
  int corner[3];
  for (int k = 0; k < 3; ++k) corner[k] = free_index_[face_corner_[f][k]];
  const double r1[3] = {-(a + b), a, b}, r2[3] = {-d, 0, d};
  for (int block = 0; block < blocks_; ++block) {
    const int offset = block * n_free_;
    for (const double* r : {r1, r2}) {
      for (int k = 0; k < 3; ++k)
        if (corner[k] >= 0 && r[k] != 0) columns.emplace_back(offset + corner[k], next_column, r[k]);
      ++next_column;
    }
  }
  return true;
}

void Stitcher::refactor_or_update(const std::vector<Eigen::Triplet<double>>& columns, int rank,
                                  bool can_update) {
  take_split_when_due();
  if (split_ || schur_) {  // (no low-rank update of a split factorisation or through the Schur complement)
    factorize_system();
    return;
  }
  // A rank-k update costs about k sparse column passes over L; a
  // refactorisation, CHOLMOD's supernodal BLAS over all of it. Measured on
  // real meshes (15k-75k faces), the update wins up to about k = 2% of the
  // unknowns with one block, 1% with the coupled [u; v; alpha] system (whose
  // solves after an update also run on the slower simplicial factor, about
  // 3 per re-weighting iteration). A fixed rule, not a measured time, so
  // that the same input takes the same path on any machine and at any load.
  const double fraction = blocks_ == 1 ? 0.02 : 0.01;
  const bool update = can_update && cholesky_.stats().factorizations > 0 && rank > 0 &&
                      rank <= fraction * static_cast<double>(M_.cols());
  if (update) {
    Eigen::SparseMatrix<double> U(M_.cols(), rank);
    U.setFromTriplets(columns.begin(), columns.end());
    if (cholesky_.update(U)) {
      ++stats_.updated_solves;
      return;
    }
  }
  cholesky_.factorize(M_);
}

bool Stitcher::add_scale_weights(const std::vector<double>& scale_weight,
                                 std::vector<Eigen::Triplet<double>>* columns, int* rank, bool* can_update) {
  const int a0 = 2 * n_free_;
  bool changed = false;
  for (int a = 0; a < n_alpha_; ++a) {  // W (alpha - 1)^2 prefers alpha = 1
    const double delta = scale_weight[a] - scale_weight_[a];
    if (delta == 0) continue;
    h_values_[slot(a0 + a, a0 + a)] += delta;
    rhs_(a0 + a, 0) += delta;
    scale_weight_[a] = scale_weight[a];
    changed = true;
    if (!columns) continue;
    if (delta > 0) columns->emplace_back(a0 + a, (*rank)++, std::sqrt(delta));
    else *can_update = false;
  }
  return changed;
}

void Stitcher::fix_rho() {
  if (rho_ > 0) return;
  double largest = 0;
  for (int c = 0; c < M_.cols(); ++c) largest = std::max(largest, std::abs(h_values_[M_.outerIndexPtr()[c]]));
  rho_ = 1e4 * largest;
}

void Stitcher::fill_values() {
  double* values = M_.valuePtr();
  for (size_t k = 0; k < h_values_.size(); ++k) values[k] = h_values_[k] + rho_ * ctc_values_[k];
}

void Stitcher::factorize_ahead(const std::vector<double>& face_weight) {
  if (stats().cholesky.factorizations > 0 || rhs_pending_)
    throw SolverError("step 2: factorize_ahead only before the first solve");
  if (blocks_ == 2 && !schur_ready()) return analyse_ahead();  // (the coupled matrix depends on theta)
  const auto start = std::chrono::steady_clock::now();
  find_face_slots();
  for (size_t f = 0; f < weight_.size(); ++f) {
    add_face(static_cast<int>(f), face_weight[f] - weight_[f], Terms::matrix);
    weight_[f] = face_weight[f];
  }
  rhs_pending_ = true;
  if (blocks_ == 1) {
    stats_.assemble += seconds_since(start);
    cholesky_.factorize(M_);
    return;
  }
  // The scales' terms and rho as the first solve would add them (the same
  // sums in the same order), then A alone: it does not depend on theta.
  add_scale_weights(initial_scale_weights());
  fix_rho();
  fill_values();
  stats_.assemble += seconds_since(start);
  a_ahead_ = schur_->factorize_a(M_);
  if (!a_ahead_) schur_.reset();  // (the first solve factorises M whole)
}

std::vector<int> Stitcher::order_by_vertices() {
  if (blocks_ != 1 || cholesky_.stats().factorizations > 0)
    throw SolverError("step 2: order_by_vertices needs a Stitcher without rows, before its first solve");
  std::vector<int> order = SparseCholesky::amd_order(M_);
  std::vector<int> vertices(order.size());
  for (size_t k = 0; k < order.size(); ++k) vertices[k] = free_vertex_[order[k]];
  cholesky_.use_order(std::move(order));
  return vertices;
}

void Stitcher::analyse_ahead() {
  if (cholesky_.stats().factorizations > 0)
    throw SolverError("step 2: analyse_ahead only before the first solve");
  if (schur_ready()) return schur_->analyse();  // (coupled only)
  if (split_ready()) return;  // (coupled only)
  cholesky_.analyse(M_);  // the pattern's: M_'s values are not read
}

std::vector<double> Stitcher::initial_scale_weights() const {
  std::vector<double> w(n_alpha_);
  for (int a = 0; a < n_alpha_; ++a) w[a] = kScaleStiffness * scale_sized_[a];
  return w;
}

void Stitcher::place_pins() {
  for (const PinTarget& p : constraints_->pins) {
    if (free_index_[p.vertex] != -1) throw SolverError("step 2: the pins moved to other vertices");
    fixed_uv_.row(p.vertex) = p.uv.transpose();
  }
}

bool Stitcher::set_rotations(std::vector<double> theta, const IslandConstraints* moved_pins) {
  if (!rhs_pending_ && cholesky_.stats().factorizations > 0)
    throw SolverError("step 2: set_rotations only after factorize_ahead or analyse_ahead");
  theta_ = std::move(theta);
  if (moved_pins) {  // (the face terms read the pins at the first solve, the rows below)
    constraints_ = moved_pins;
    if (pinned_) place_pins();
  }
  if (blocks_ == 1) return true;  // the rows alone depend on theta before a solve
  const auto start = std::chrono::steady_clock::now();
  const Eigen::SparseMatrix<double> before = C_;
  build_constraint_rows(*constraints_);
  const bool same = before.rows() == C_.rows() && before.cols() == C_.cols() &&
                    before.nonZeros() == C_.nonZeros() &&
                    std::equal(before.outerIndexPtr(), before.outerIndexPtr() + before.outerSize() + 1,
                               C_.outerIndexPtr()) &&
                    std::equal(before.innerIndexPtr(), before.innerIndexPtr() + before.nonZeros(),
                               C_.innerIndexPtr());
  if (same) fill_ctc_values(lower_ctc());
  stats_.setup += seconds_since(start);
  return same;
}

StitchResult Stitcher::solve(const std::vector<double>& face_weight,
                             const std::vector<double>& scale_weight, Accuracy accuracy) {
  const auto start = std::chrono::steady_clock::now();
  const bool first = stats().cholesky.factorizations == 0;
  find_face_slots();
  if (rhs_pending_) {  // factorize_ahead assembled the matrix only
    for (size_t f = 0; f < weight_.size(); ++f) add_face(static_cast<int>(f), weight_[f], Terms::rhs);
    rhs_pending_ = false;
  }
  std::vector<Eigen::Triplet<double>> columns;
  int rank = 0;
  bool can_update = !first, changed = false;
  for (size_t f = 0; f < weight_.size(); ++f) {
    if (face_weight[f] == weight_[f]) continue;
    const double delta = face_weight[f] - weight_[f];
    add_face(static_cast<int>(f), delta);
    weight_[f] = face_weight[f];
    changed = true;
    if (first) continue;
    ++stats_.changed_faces;
    if (can_update && !(delta > 0 && face_update_columns(static_cast<int>(f), delta, columns, rank)))
      can_update = false;
  }
  const bool faces_changed = changed;
  if (add_scale_weights(scale_weight, &columns, &rank, &can_update)) changed = true;
  if (blocks_ == 1) {  // u and v decouple: one matrix, two right-hand sides
    stats_.assemble += seconds_since(start);
    // Re-weighting has begun: its later factorisations may take the split.
    if (!first && changed && !split_tried_) {
      split_tried_ = true;
      start_split_analysis(M_, false);
    }
    if (first) cholesky_.factorize(M_);
    else if (changed) refactor_or_update(columns, rank, can_update);
    const Eigen::MatrixXd x = solve_system(rhs_);
    return expand(x.col(0), x.col(1), Eigen::VectorXd());
  }

  fix_rho();
  fill_values();
  stats_.assemble += seconds_since(start);
  if (a_ahead_) {  // A factorised ahead (factorize_ahead): W and S from step 1's rows
    a_ahead_ = false;
    if (faces_changed) {
      factorize_system();
    } else if (schur_->complete(M_)) {
      schur_current_ = true;
    } else {
      schur_.reset();
      factorize_system();
    }
  } else if (first) {
    factorize_system();
  } else {
    // Re-weighting has begun: the Schur complement's later factorisations
    // of A may take the split (its sides simplicial for W's sparse solves).
    if (changed && !a_split_tried_ && schur_) {
      a_split_tried_ = true;
      start_split_analysis(schur_->a_pattern(), true);
    }
    refactor_or_update(columns, rank, can_update);
  }

  draft_ = accuracy == Accuracy::draft;
  return solve_multipliers(row_tolerance(draft_ ? kDraftTolerance : kExactTolerance), !draft_);
}

StitchResult Stitcher::polish() {
  if (!draft_) throw SolverError("step 2: polish without a draft solve");
  draft_ = false;
  return solve_multipliers(row_tolerance(kExactTolerance), true);
}

StitchResult Stitcher::solve_multipliers(double tolerance, bool check) {
  Eigen::VectorXd x;
  double violation = 0;
  for (int it = 0; it < 100; ++it) {
    x = solve_system(rhs_.col(0) + Ct_ * (rho_ * d_ - lambda_));
    ++stats_.multiplier_solves;
    const Eigen::VectorXd r = C_ * x - d_;
    violation = r.cwiseAbs().maxCoeff();
    lambda_ += rho_ * r;  // also after the last: the next solve starts from it
    if (violation < tolerance) break;
  }
  if (check && !(violation < 1e3 * tolerance)) {
    // the edge equations contradict each other (or the pins): name the
    // owners, each independent conflict apart (pins join them all); a group
    // whose rows miss by no more than step 2 accepts is none: it only
    // waited on the others
    const Eigen::VectorXd r = C_ * x - d_;
    const double missed = 1e-3 * violation;
    std::vector<MissedRows> groups = missed_row_groups(C_, r, missed, row_owner_, n_free_);
    // pins are no rows: they count among the causes all the same
    std::string with_pins;
    if (pinned_) {
      std::set<int> pins, owners;
      for (const PinTarget& p : constraints_->pins) pins.insert(p.owner);
      with_pins = " with the pins (constraints " + index_list(pins, 8) + ")";
      for (const MissedRows& group : groups) owners.insert(group.owners.begin(), group.owners.end());
      groups = {{std::vector<int>(owners.begin(), owners.end()), violation}};
    }
    std::vector<InputError> conflicts;
    for (const MissedRows& group : groups) {
      if (group.worst < 1e3 * tolerance) continue;
      conflicts.emplace_back("constraints " + index_list(group.owners) + " cannot all hold in the plane" + with_pins +
                             " (their edges miss by " + std::to_string(group.worst) + " of the island's size)");
    }
    throw_together(conflicts);
  }
  return expand(x.segment(0, n_free_), x.segment(n_free_, n_free_), x.tail(n_alpha_));
}

StitchResult Stitcher::expand(const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                              Eigen::VectorXd alpha) const {
  StitchResult out;
  out.uv = fixed_uv_;
  for (size_t i = 0; i < free_index_.size(); ++i)
    if (free_index_[i] >= 0) out.uv.row(i) << u(free_index_[i]), v(free_index_[i]);
  out.alpha = std::move(alpha);
  return out;
}

}  // namespace cuv
