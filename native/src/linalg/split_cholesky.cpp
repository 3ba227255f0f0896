#include "cuv/linalg/split_cholesky.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <utility>

#include <metis.h>

#include "cuv/cancel.h"
#include "cuv/errors.h"
#include "cuv/linalg/pattern.h"
#include "cuv/parallel.h"
#include "cuv/timer.h"

namespace cuv {
namespace {

// METIS's vertex separator of the graph of A (lower triangle): per row 0
// or 1 for the sides, 2 for the separator; empty if it failed. Called
// directly, not through cholmod_bisect, for the balance: the sides run side
// by side, and METIS's default lets one be 1.2 times the other (armadillo
// with constraints: 31404 and 21228 rows). At 1.03 (ufactor 30) the
// separator grows a little (138 -> 210 rows) and, CLI medians of 3 over the
// 8 meshes that split with the benchmark's constraint sets, 4.19 -> 4.05 s
// (armadillo 0.92 -> 0.86 s, bunny00 0.63 -> 0.60 s); at 1.001 4.09 s.
std::vector<int> bisect(const Eigen::SparseMatrix<double>& A) {
  const int n = static_cast<int>(A.rows());
  std::vector<idx_t> start(n + 1, 0);  // both triangles, no diagonal
  for (int c = 0; c < n; ++c)
    for (int q = A.outerIndexPtr()[c]; q < A.outerIndexPtr()[c + 1]; ++q)
      if (A.innerIndexPtr()[q] != c) ++start[A.innerIndexPtr()[q] + 1], ++start[c + 1];
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<idx_t> next(start.begin(), start.end() - 1), neighbours(start[n]);
  for (int c = 0; c < n; ++c)
    for (int q = A.outerIndexPtr()[c]; q < A.outerIndexPtr()[c + 1]; ++q) {
      const int r = A.innerIndexPtr()[q];
      if (r == c) continue;
      neighbours[next[r]++] = c;
      neighbours[next[c]++] = r;
    }
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_UFACTOR] = 30;
  idx_t vertices = n, separator = 0;
  std::vector<idx_t> part(n, 0);
  if (METIS_ComputeVertexSeparator(&vertices, start.data(), neighbours.data(), nullptr, options, &separator,
                                   part.data()) != METIS_OK)
    return {};
  return std::vector<int>(part.begin(), part.end());
}

// job(0) and job(1) side by side, in the caller's island scope; the first
// side's error first.
void on_both_sides(const std::function<void(int)>& job) { parallel_for({0, 1}, 2, job); }

}  // namespace

SplitCholesky::SplitCholesky(std::string what, bool simplicial_sides)
    : what_(std::move(what)), simplicial_sides_(simplicial_sides) {}
SplitCholesky::~SplitCholesky() = default;

bool SplitCholesky::analyse(const Eigen::SparseMatrix<double>& A) {
  if (analysed_) throw SolverError(what_ + ": a factorisation in two halves is analysed once");
  analysed_ = true;
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(A.rows());
  const std::vector<int> part = bisect(A);
  if (part.empty()) return false;
  for (int r = 0; r < n; ++r) {
    if (part[r] < 2) sides_[part[r]].rows.push_back(r);
    else separator_.push_back(r);
  }
  if (separator_.empty() || sides_[0].rows.empty() || sides_[1].rows.empty()) return false;
  const int k = static_cast<int>(separator_.size());
  std::vector<int> in_separator(n, -1);
  for (int s = 0; s < k; ++s) in_separator[separator_[s]] = s;
  std::array<std::vector<int>, 2> local;  // A's row -> K's, -1 outside
  for (int x = 0; x < 2; ++x) {
    Side& side = sides_[x];
    side.side_rows = static_cast<int>(side.rows.size());
    side.rows.insert(side.rows.end(), separator_.begin(), separator_.end());
    local[x].assign(n, -1);
    for (size_t l = 0; l < side.rows.size(); ++l) local[x][side.rows[l]] = static_cast<int>(l);
  }
  part_ = part;
  local_.resize(n);
  for (int r = 0; r < n; ++r) local_[r] = part[r] < 2 ? local[part[r]][r] : in_separator[r];

  // Each side's lower triangle by counting sort: (column, row) with A's
  // value index. (K puts S last: an entry of A's lower triangle between a
  // side's row and an earlier row of S lands in K's upper one, so it turns.)
  std::array<std::vector<std::array<int, 3>>, 2> entries;
  for (int c = 0; c < n; ++c)
    for (int q = A.outerIndexPtr()[c]; q < A.outerIndexPtr()[c + 1]; ++q) {
      const int r = A.innerIndexPtr()[q];
      if (r < c) continue;
      if (part[r] < 2 && part[c] < 2 && part[r] != part[c])
        throw SolverError(what_ + ": the separator leaves an entry between the sides");
      if (part[r] == 2 && part[c] == 2) separator_entries_.push_back({in_separator[r], in_separator[c], q});
      for (int x = 0; x < 2; ++x)
        if (local[x][r] >= 0 && local[x][c] >= 0)
          entries[x].push_back({std::min(local[x][r], local[x][c]), std::max(local[x][r], local[x][c]), q});
    }
  for (int x = 0; x < 2; ++x) {
    Side& side = sides_[x];
    const int m = static_cast<int>(side.rows.size());
    std::vector<int> outer(m + 1, 0);
    for (const auto& e : entries[x]) ++outer[e[0] + 1];
    for (int c = 0; c < m; ++c) outer[c + 1] += outer[c];
    std::vector<int> next(outer.begin(), outer.end() - 1);
    std::vector<std::pair<int, int>> slots(entries[x].size());  // (row, A's value index)
    for (const auto& e : entries[x]) slots[next[e[0]]++] = {e[1], e[2]};
    std::vector<int> inner(slots.size());
    side.from.resize(slots.size());
    for (int c = 0; c < m; ++c) {
      std::sort(slots.begin() + outer[c], slots.begin() + outer[c + 1]);
      for (int j = outer[c]; j < outer[c + 1]; ++j) inner[j] = slots[j].first, side.from[j] = slots[j].second;
    }
    side.K = zero_matrix(m, outer, inner);
    // AMD on the side alone, then S: exactly this order, so that S's rows
    // are the factor's last.
    std::vector<int> order = SparseCholesky::amd_order(side.K.topLeftCorner(side.side_rows, side.side_rows));
    for (int s = 0; s < k; ++s) order.push_back(side.side_rows + s);
    side.cholesky = std::make_unique<SparseCholesky>(what_);
    side.cholesky->use_order(std::move(order), true);
    if (simplicial_sides_) side.cholesky->use_simplicial();
    side.cholesky->analyse(side.K);
    stats_.estimated_bytes += side.cholesky->stats().estimated_bytes;
  }
  // Each side checked its own factor against the memory limit; both are
  // held at once, with the dense blocks on S (T and T T^T per side, the
  // system's factor).
  stats_.estimated_bytes += 5.0 * 8.0 * double(k) * double(k);
  check_memory(stats_.estimated_bytes, "its step 2 factorisation");
  stats_.analyse += seconds_since(start);
  return true;
}

bool SplitCholesky::factorize_side(Side& side, const Eigen::SparseMatrix<double>& A) {
  double* values = side.K.valuePtr();
  for (size_t j = 0; j < side.from.size(); ++j) values[j] = A.valuePtr()[side.from[j]];
  if (!side.cholesky->try_factorize(side.K)) return false;
  const int k = static_cast<int>(separator_.size());
  side.T = side.cholesky->trailing_block(k);
  side.G = Eigen::MatrixXd::Zero(k, k);
  side.G.selfadjointView<Eigen::Lower>().rankUpdate(side.T);
  return true;
}

bool SplitCholesky::try_factorize(const Eigen::SparseMatrix<double>& A) {
  if (!sides_[0].cholesky) throw SolverError(what_ + ": factorisation in two halves before its analysis");
  const auto start = std::chrono::steady_clock::now();
  std::array<bool, 2> definite = {false, false};
  const BlasThreads one_each(1);  // (unwrap() sets it too; two levels of threads only contend)
  on_both_sides([&](int x) { definite[x] = factorize_side(sides_[x], A); });
  ++stats_.factorizations;
  if (!definite[0] || !definite[1]) return false;
  // H_SS - (H_SS - T_0 T_0^T) - (H_SS - T_1 T_1^T), its lower triangle
  Eigen::MatrixXd S = sides_[0].G + sides_[1].G;
  for (const auto& [i, j, q] : separator_entries_) S(i, j) -= A.valuePtr()[q];
  schur_.compute(S);
  if (schur_.info() != Eigen::Success) return false;
  stats_.last_factorize = seconds_since(start);
  stats_.factorize += stats_.last_factorize;
  stats_.factor_nonzeros = sides_[0].cholesky->stats().factor_nonzeros +
                           sides_[1].cholesky->stats().factor_nonzeros;
  return true;
}

void SplitCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!try_factorize(A))
    throw SolverError(what_ + ": CHOLMOD could not factorise the matrix (not positive definite)");
}

Eigen::MatrixXd SplitCholesky::solve(const Eigen::MatrixXd& rhs) const {
  const auto start = std::chrono::steady_clock::now();
  Eigen::MatrixXd out = backward(forward(rhs));
  stats_.solve += seconds_since(start);
  ++stats_.solves;
  return out;
}

Eigen::MatrixXd SplitCholesky::forward(const Eigen::MatrixXd& rhs) const {
  if (stats_.factorizations == 0) throw SolverError(what_ + ": solve without a factorisation");
  const int k = static_cast<int>(separator_.size());
  const Eigen::Index m = rhs.cols();
  // Each side forward with [f_X; 0]: (L_XX^-1 f_X, t) where T t = -L_SX L_XX^-1 f_X,
  // so H_SX H_XX^-1 f_X = -T t, and S's rows of L^-1 f are L_S^-1 (f_S - sum of L_SX L_XX^-1 f_X).
  Eigen::MatrixXd y(rhs.rows(), m);
  std::array<Eigen::MatrixXd, 2> moved;
  on_both_sides([&](int x) {
    const Side& side = sides_[x];
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(side.rows.size()), m);
    for (int l = 0; l < side.side_rows; ++l) b.row(l) = rhs.row(side.rows[l]);
    const Eigen::MatrixXd z = side.cholesky->forward(b);
    y.middleRows(offset(x), side.side_rows) = z.topRows(side.side_rows);
    moved[x] = side.T.triangularView<Eigen::Lower>() * z.bottomRows(k);
  });
  Eigen::MatrixXd on_separator(k, m);
  for (int s = 0; s < k; ++s) on_separator.row(s) = rhs.row(separator_[s]);
  y.bottomRows(k) = schur_.matrixL().solve(on_separator + moved[0] + moved[1]);
  return y;
}

Eigen::MatrixXd SplitCholesky::backward(const Eigen::MatrixXd& y) const {
  if (stats_.factorizations == 0) throw SolverError(what_ + ": solve without a factorisation");
  const int k = static_cast<int>(separator_.size());
  const Eigen::MatrixXd xs = schur_.matrixU().solve(y.bottomRows(k));
  // Each side back with S's part set to T^T x_S: its rows come out as
  // H_XX^-1 (f_X - H_XS x_S).
  Eigen::MatrixXd out(y.rows(), y.cols());
  for (int s = 0; s < k; ++s) out.row(separator_[s]) = xs.row(s);
  on_both_sides([&](int x) {
    const Side& side = sides_[x];
    Eigen::MatrixXd z(static_cast<Eigen::Index>(side.rows.size()), y.cols());
    z.topRows(side.side_rows) = y.middleRows(offset(x), side.side_rows);
    z.bottomRows(k) = side.T.triangularView<Eigen::Lower>().transpose() * xs;
    const Eigen::MatrixXd b = side.cholesky->backward(z);
    for (int l = 0; l < side.side_rows; ++l) out.row(side.rows[l]) = b.row(l);
  });
  return out;
}

bool SplitCholesky::forward_sparse(const Sparse& b, Sparse& out) const {
  if (stats_.factorizations == 0) throw SolverError(what_ + ": solve without a factorisation");
  if (!simplicial_sides_) return false;
  const int k = static_cast<int>(separator_.size());
  std::array<Sparse, 2> on_side;
  Eigen::VectorXd on_separator = Eigen::VectorXd::Zero(k);
  for (const auto& [row, value] : b) {
    if (part_[row] < 2) on_side[part_[row]].emplace_back(local_[row], value);
    else on_separator(local_[row]) += value;
  }
  out.clear();
  Sparse w;
  for (int x = 0; x < 2; ++x) {
    if (on_side[x].empty()) continue;
    const Side& side = sides_[x];
    if (!side.cholesky->forward_sparse(on_side[x], w)) return false;
    Eigen::VectorXd t = Eigen::VectorXd::Zero(k);
    for (const auto& [row, value] : w) {
      if (row < side.side_rows) out.emplace_back(offset(x) + row, value);
      else t(row - side.side_rows) = value;
    }
    on_separator += side.T.triangularView<Eigen::Lower>() * t;
  }
  const Eigen::VectorXd ys = schur_.matrixL().solve(on_separator);
  const int first = static_cast<int>(part_.size()) - k;
  for (int s = 0; s < k; ++s)
    if (ys(s) != 0) out.emplace_back(first + s, ys(s));
  return true;
}

}  // namespace cuv
