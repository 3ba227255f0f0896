// The factorisation in two halves (split_cholesky.h) and the pieces of
// SparseCholesky it stands on: the same solutions as one factorisation.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include <Eigen/Dense>

#include "cuv/cancel.h"
#include "cuv/errors.h"
#include "cuv/frames.h"
#include "cuv/islands.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/split_cholesky.h"
#include "cuv/lower_constraints.h"
#include "cuv/rotations.h"
#include "cuv/solve_island.h"
#include "cuv/stitch.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace cuv_test {
namespace {

Eigen::MatrixXd right_hand_sides(Eigen::Index n) {
  Eigen::MatrixXd b(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) b.row(k) << std::sin(0.3 * k), std::cos(0.7 * k);
  return b;
}

// With an exact order that puts k rows last, forward and backward make up
// the solve, and the factor's last block T has T T^T = the dense Schur
// complement onto those rows; for a simplicial factor (small) and a
// supernodal one (large).
TEST(SplitCholesky, FactorPiecesMatchTheDenseAlgebra) {
  for (int g : {8, 40}) {
    const Eigen::SparseMatrix<double> A = grid_laplacian(g);
    const int n = g * g, k = 2 * g;  // the last two grid rows: a separator
    std::vector<int> order;
    for (int r = 0; r < n; ++r) order.push_back((r + k) % n);  // rows k.. first, then 0..k-1
    cuv::SparseCholesky chol("test");
    chol.use_order(order, true);
    chol.factorize(A);
    const Eigen::MatrixXd b = right_hand_sides(n);
    EXPECT_LT((chol.backward(chol.forward(b)) - chol.solve(b)).cwiseAbs().maxCoeff(), 1e-12) << g;

    const Eigen::MatrixXd dense = Eigen::MatrixXd(Eigen::SparseMatrix<double>(A.selfadjointView<Eigen::Lower>()));
    const Eigen::MatrixXd H_SS = dense.topLeftCorner(k, k), H_SX = dense.topRightCorner(k, n - k);
    const Eigen::MatrixXd H_XX = dense.bottomRightCorner(n - k, n - k);
    const Eigen::MatrixXd schur = H_SS - H_SX * H_XX.llt().solve(H_SX.transpose());
    const Eigen::MatrixXd T = chol.trailing_block(k);
    EXPECT_EQ(T.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT((T * T.transpose() - schur).cwiseAbs().maxCoeff(), 1e-10 * schur.cwiseAbs().maxCoeff()) << g;
  }
}

TEST(SplitCholesky, SolvesAsOneFactorisation) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(60);
  cuv::SplitCholesky split("test");
  ASSERT_TRUE(split.analyse(A));
  EXPECT_GT(split.separator_size(), 0);
  EXPECT_LT(split.separator_size(), 200);  // about one grid row
  EXPECT_GT(split.side_size(0), 1000);
  EXPECT_GT(split.side_size(1), 1000);
  ASSERT_TRUE(split.try_factorize(A));
  const Eigen::MatrixXd b = right_hand_sides(A.rows());
  const Eigen::MatrixXd x = split.solve(b);
  const Eigen::SparseMatrix<double> symmetric = A.selfadjointView<Eigen::Lower>();
  EXPECT_LT((symmetric * x - b).cwiseAbs().maxCoeff(), 1e-9);
  cuv::SparseCholesky whole("test");
  whole.factorize(A);
  EXPECT_LT((whole.solve(b) - x).cwiseAbs().maxCoeff(), 1e-10);

  // the same pattern with other values: a refactorisation
  const Eigen::SparseMatrix<double> doubled = 2.0 * A;
  ASSERT_TRUE(split.try_factorize(doubled));
  EXPECT_LT((split.solve(b) - 0.5 * x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(split.stats().factorizations, 2);
}

// As one lower triangular factor over its own row order: backward(forward(b))
// is the solve, and forward_sparse (simplicial sides only) gives forward()'s
// entries of a sparse b, none of the rows it leaves out nonzero.
TEST(SplitCholesky, ForwardAndBackwardMakeUpTheSolve) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(60);
  cuv::SplitCholesky split("test", true);
  ASSERT_TRUE(split.analyse(A));
  ASSERT_TRUE(split.try_factorize(A));
  const Eigen::MatrixXd b = right_hand_sides(A.rows());
  EXPECT_LT((split.backward(split.forward(b)) - split.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
  cuv::SplitCholesky::Sparse sparse, out;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(A.rows(), 1);
  for (int r : {5, 6, 7, 65, 1800, 3599}) {  // a short chain near one corner, and two stray rows
    sparse.emplace_back(r, 1.0 + 0.1 * r);
    dense(r, 0) = 1.0 + 0.1 * r;
  }
  ASSERT_TRUE(split.forward_sparse(sparse, out));
  const Eigen::MatrixXd expected = split.forward(dense);
  Eigen::VectorXd got = Eigen::VectorXd::Zero(A.rows());
  for (const auto& [row, value] : out) got(row) = value;
  EXPECT_LT((got - expected.col(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(out.size(), static_cast<size_t>(A.rows()));  // (sparse: not every row)
  cuv::SplitCholesky sides_as_cholmod_chooses("test");  // (not asked for simplicial sides)
  ASSERT_TRUE(sides_as_cholmod_chooses.analyse(A));
  ASSERT_TRUE(sides_as_cholmod_chooses.try_factorize(A));
  EXPECT_FALSE(sides_as_cholmod_chooses.forward_sparse(sparse, out));
}

TEST(SplitCholesky, RefusesWhatDoesNotSplitOrIsIndefiniteOrASecondAnalysis) {
  Eigen::SparseMatrix<double> clique(40, 40);  // every row coupled to every other: no two sides
  for (int c = 0; c < 40; ++c)
    for (int r = c; r < 40; ++r) clique.insert(r, c) = r == c ? 100.0 : 1.0;
  clique.makeCompressed();
  cuv::SplitCholesky none("test");
  EXPECT_FALSE(none.analyse(clique));

  Eigen::SparseMatrix<double> A = grid_laplacian(30);
  A.coeffRef(450, 450) = -1e3;  // one negative pivot, wherever it lands
  cuv::SplitCholesky split("test");
  ASSERT_TRUE(split.analyse(A));
  EXPECT_FALSE(split.try_factorize(A));
  EXPECT_THROW(split.analyse(A), cuv::SolverError);  // its sides are taken
}

// A g x g bumpy grid, one island, with a line along grid row `row` (columns
// from..to) and a hexagonal circle about (centre, centre) of that radius,
// lowered, and step 1's frames.
struct ConstrainedGrid {
  std::vector<cuv::Island> islands;
  cuv::PreparedIsland prepared;
  std::vector<cuv::IslandConstraints> lowered;
  std::vector<double> theta;
  const cuv::TriMesh& mesh() const { return islands[0].mesh; }
};
ConstrainedGrid constrained_grid(int g, int row, int from, int to, int centre, int radius) {
  cuv::MeshInput in = grid(g, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  cuv::Constraint line;
  line.type = cuv::ConstraintType::Line;
  line.vertices = grid_row(g, row, from, to);
  cuv::Constraint circle;
  circle.type = cuv::ConstraintType::Circle;
  circle.closed = true;
  circle.vertices = grid_hexagon(g, centre, centre, radius);
  in.constraints = {line, circle};
  ConstrainedGrid out;
  out.islands = cuv::cut_along_seams(in);
  out.prepared = cuv::prepare_island(out.islands.at(0));
  out.lowered = cuv::lower_constraints(in, out.islands, {out.prepared});
  const std::vector<double> w = cuv::solve_rotations(
      cuv::build_rotation_system(out.mesh(), out.prepared.frames, out.prepared.topology, &out.lowered[0]),
      "test");
  out.theta = cuv::propagate_frames(out.mesh(), out.prepared.frames, w);
  return out;
}

// Step 2 with constraint rows on 20k unknowns, the coupled system
// factorised whole: with a second thread in halves, and the UVs (and
// scales) are the one factorisation's, through a refactorisation too; and
// those of the scales' Schur complement (scale_schur.h), which serves
// there by default.
TEST(SplitCholesky, CoupledStepTwoGivesTheSameUvs) {
  const ConstrainedGrid island = constrained_grid(100, 50, 10, 90, 20, 6);
  const cuv::TriMesh& mesh = island.mesh();
  const cuv::PreparedIsland& prepared = island.prepared;
  const std::vector<cuv::IslandConstraints>& lowered = island.lowered;
  const std::vector<double>& theta = island.theta;

  using Coupled = cuv::Stitcher::CoupledSolve;
  auto solve_with = [&](int threads, cuv::StitchStats& stats, Coupled coupled = Coupled::whole) {
    const cuv::Options options;
    const cuv::IslandContext context{&options, "test island", 0.0, threads};
    const cuv::IslandScope scope(context);
    cuv::Stitcher stitcher(mesh, prepared.frames, theta, &lowered[0], true, coupled);
    std::vector<double> weight(mesh.n_faces(), 1.0);
    std::vector<double> scale(stitcher.scale_unknowns(), 1.0);
    stitcher.solve(weight, scale);
    for (size_t f = 0; f < weight.size(); f += 3) weight[f] *= 4;
    const cuv::StitchResult r = stitcher.solve(weight, scale);
    stats = stitcher.stats();
    return r;
  };
  cuv::StitchStats one_stats, split_stats, schur_stats;
  const cuv::StitchResult one = solve_with(1, one_stats);
  const cuv::StitchResult halves = solve_with(2, split_stats);
  const cuv::StitchResult schur = solve_with(2, schur_stats, Coupled::schur_where_it_applies);
  EXPECT_EQ(one_stats.split_separator, 0);
  EXPECT_GT(split_stats.split_separator, 0);
  EXPECT_EQ(schur_stats.split_separator, 0);
  EXPECT_EQ(schur_stats.cholesky.factorizations, 2);
  EXPECT_LT((one.uv - schur.uv).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((one.alpha - schur.alpha).cwiseAbs().maxCoeff(), 1e-8);
  // The rows hold to 1e-13 either way; the two factorisations round
  // differently, which rho (1e4 x H's diagonal) amplifies to about 2e-9 on
  // this island of size 1. A wrong solve misses by the weights' change.
  EXPECT_LT((one.uv - halves.uv).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((one.alpha - halves.alpha).cwiseAbs().maxCoeff(), 1e-8);
}

// `one` (made on one thread) and `halves` (on two) solved in turn, each
// solve with its own re-weighting, until `halves` takes a split (at most 30
// solves): the same UVs and scales to `tolerance` at every solve, the split
// taken by the factorisation of re-weighting iteration `due` (solve `due`
// after the first), whenever its analysis finished: with `pause`, each
// iteration leaves the analysis time to finish before the next, and
// without, the due one waits for it. As many factorisations either way.
void expect_split_taken_in_turn(cuv::Stitcher& one, cuv::Stitcher& halves, const cuv::TriMesh& mesh,
                                const std::vector<double>& scale, double tolerance,
                                std::optional<cuv::IslandScope>& scope, const cuv::IslandContext& one_thread,
                                const cuv::IslandContext& two_threads, int due, bool pause) {
  int split_from = -1;
  for (int solve = 0; solve < 30 && split_from < 0; ++solve) {
    std::vector<double> weight(mesh.n_faces(), 1.0);
    for (size_t f = 0; f < weight.size(); f += 3 + solve) weight[f] = 1.0 + solve;
    scope.emplace(one_thread);
    const cuv::StitchResult a = one.solve(weight, scale);
    scope.emplace(two_threads);
    const cuv::StitchResult b = halves.solve(weight, scale);
    EXPECT_LT((a.uv - b.uv).cwiseAbs().maxCoeff(), tolerance) << solve;
    if (a.alpha.size()) EXPECT_LT((a.alpha - b.alpha).cwiseAbs().maxCoeff(), tolerance) << solve;
    if (halves.stats().split_separator > 0) split_from = solve;
    if (pause && solve >= 1) std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the analysis's turn
  }
  EXPECT_EQ(split_from, due);
  EXPECT_EQ(one.stats().split_separator, 0);
  EXPECT_EQ(halves.stats().cholesky.factorizations, one.stats().cholesky.factorizations);
}

// Step 2 without rows on a grid of (cells + 1)^2 unknowns: with a second
// thread the one-block system is analysed for the split from the first
// re-weighting iteration on, the solves go on meanwhile, and the
// factorisations from iteration `due` on take the split; the UVs are the
// one factorisation's at every solve. With pins the Stitcher is analysed
// ahead first, as StitchAhead does with rows or pins.
void expect_one_block_split(const std::vector<cuv::Constraint>& pins, bool pause, int cells = 130,
                            int due = 3) {
  cuv::MeshInput in = grid(cells, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
  in.constraints = pins;
  std::vector<cuv::Island> islands = cuv::cut_along_seams(in);
  const cuv::PreparedIsland prepared = cuv::prepare_island(islands.at(0));
  const std::vector<cuv::IslandConstraints> lowered = cuv::lower_constraints(in, islands, {prepared});
  const cuv::TriMesh& mesh = islands[0].mesh;
  const std::vector<double> w =
      cuv::solve_rotations(cuv::build_rotation_system(mesh, prepared.frames, prepared.topology), "test");
  const std::vector<double> theta = cuv::propagate_frames(mesh, prepared.frames, w);
  const cuv::IslandConstraints* constraints = pins.empty() ? nullptr : &lowered[0];
  const cuv::Options options;
  const cuv::IslandContext one_thread{&options, "test island", 0.0, 1};
  const cuv::IslandContext two_threads{&options, "test island", 0.0, 2};
  std::optional<cuv::IslandScope> scope(std::in_place, one_thread);
  cuv::Stitcher one(mesh, prepared.frames, theta, constraints, true);
  scope.emplace(two_threads);
  cuv::Stitcher halves(mesh, prepared.frames, theta, constraints, true);
  ASSERT_FALSE(halves.has_rows());
  if (constraints) halves.analyse_ahead();
  expect_split_taken_in_turn(one, halves, mesh, {}, 1e-9, scope, one_thread, two_threads, due, pause);
}

// 17k unknowns: the third re-weighting iteration, whether the analysis
// finished long before it (which took it at the second) or not yet.
TEST(SplitCholesky, OneBlockStepTwoTakesTheSplitAtTheThirdIteration) {
  expect_one_block_split({}, true);
  expect_one_block_split({}, false);
}

// From 30k unknowns (31k here), at the second.
TEST(SplitCholesky, LargerOneBlockStepTwoTakesTheSplitAtTheSecondIteration) {
  expect_one_block_split({}, true, 175, 2);
  expect_one_block_split({}, false, 175, 2);
}

// With rows, through the scales' Schur complement on 17k free vertices:
// likewise A's factorisation in two halves from the third re-weighting
// iteration, its split analysed aside; the UVs and scales those of one
// thread.
TEST(SplitCholesky, SchurStepTwoTakesASplitOfAAtTheThirdIteration) {
  const ConstrainedGrid island = constrained_grid(130, 65, 10, 120, 30, 8);
  const cuv::Options options;
  const cuv::IslandContext one_thread{&options, "test island", 0.0, 1};
  const cuv::IslandContext two_threads{&options, "test island", 0.0, 2};
  std::optional<cuv::IslandScope> scope(std::in_place, one_thread);
  cuv::Stitcher one(island.mesh(), island.prepared.frames, island.theta, &island.lowered[0], true);
  scope.emplace(two_threads);
  cuv::Stitcher halves(island.mesh(), island.prepared.frames, island.theta, &island.lowered[0], true);
  ASSERT_TRUE(halves.has_rows());
  const std::vector<double> scale(halves.scale_unknowns(), 1.0);
  expect_split_taken_in_turn(one, halves, island.mesh(), scale, 1e-8, scope, one_thread, two_threads, 3, true);
}

// Pins without rows leave one block (the pinned vertices are not unknowns):
// its split is still analysed from the first re-weighting iteration.
TEST(SplitCholesky, PinnedOneBlockStepTwoTakesTheSplitToo) {
  std::vector<cuv::Constraint> pins(2);
  for (int k = 0; k < 2; ++k) {
    pins[k].type = cuv::ConstraintType::Pin;
    pins[k].vertex = k == 0 ? 0 : 131 * 131 - 1;  // opposite corners, where they lie in the plane
    pins[k].uv = Eigen::Vector2d(k, k);
  }
  expect_one_block_split(pins, true);
}

}  // namespace
}  // namespace cuv_test
