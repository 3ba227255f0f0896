// Island solutions kept across unwraps of one mesh (cuv/island_cache.h):
// reused only where an island's input is the same, and then what a solve
// of that input gives.

#include <gtest/gtest.h>

#include "constraint_fixtures.h"
#include "cuv/island_cache.h"
#include "cuv/unwrap.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

constexpr int kN = 10;

// Two bumpy grids side by side, a line over each bump: constraint 0 on the
// first island, constraint 1 on the second.
cuv::MeshInput two_islands_with_lines() {
  cuv::MeshInput a = bumpy_grid(kN), b = bumpy_grid(kN);
  a.constraints = {line(grid_row(kN, 5, 2, 8))};
  b.constraints = {line(grid_row(kN, 4, 1, 9))};
  return side_by_side(a, b);
}

// How far the UVs of `vertices` (in faces of `in`) are from one straight
// line: the largest distance of a vertex from the chord of the ends, over
// the chord's length.
double straightness(const cuv::MeshInput& in, const cuv::Result& r, const std::vector<int>& vertices) {
  std::vector<Eigen::Vector2d> at(in.vertices.rows(), Eigen::Vector2d::Constant(NAN));
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) at[in.triangles(t, k)] = r.uv.row(3 * t + k).transpose();
  const Eigen::Vector2d p = at[vertices.front()], d = at[vertices.back()] - p;
  double worst = 0;
  for (int v : vertices) {
    const Eigen::Vector2d q = at[v] - p;
    worst = std::max(worst, std::abs(d.x() * q.y() - d.y() * q.x()) / d.squaredNorm());
  }
  return worst;
}

// Options that keep islands in `cache` and reuse them.
cuv::Options with_cache(cuv::IslandCache& cache) {
  cuv::Options options;
  options.cache = &cache;
  return options;
}

TEST(IslandCache, AnIslandWhoseConstraintsDidNotChangeIsNotSolvedAgain) {
  const cuv::MeshInput both = two_islands_with_lines();
  cuv::IslandCache cache;
  const cuv::Options cached = with_cache(cache);
  cuv::unwrap(both, cached);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.reused(), 0u);

  // The first island's line left free: the second's line is constraint 0 now.
  cuv::MeshInput second_only = both;
  second_only.constraints.erase(second_only.constraints.begin());
  const cuv::Result again = cuv::unwrap(second_only, cached);
  EXPECT_EQ(cache.reused(), 1u);
  EXPECT_EQ(cache.size(), 3u);

  // Bit for bit what a solve without the cache gives, the line still straight.
  const cuv::Result fresh = cuv::unwrap(second_only);
  ASSERT_EQ(again.uv.rows(), fresh.uv.rows());
  EXPECT_EQ((again.uv - fresh.uv).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(again.flipped_faces, fresh.flipped_faces);
  const int offset = (kN + 1) * (kN + 1);
  std::vector<int> second_line = grid_row(kN, 4, 1, 9);
  for (int& v : second_line) v += offset;
  EXPECT_LT(straightness(second_only, again, second_line), 1e-9);
  EXPECT_EQ(again.profile.at("islands_reused"), 1.0);
}

TEST(IslandCache, AnIslandMovedOrOtherOptionsAreSolvedAgain) {
  const cuv::MeshInput both = two_islands_with_lines();
  cuv::IslandCache cache;
  const cuv::Options cached = with_cache(cache);
  cuv::unwrap(both, cached);

  cuv::MeshInput moved = both;
  moved.vertices(grid_vertex(kN, 5, 5), 2) += 0.01;  // the first island's bump
  const cuv::Result r = cuv::unwrap(moved, cached);
  EXPECT_EQ(cache.reused(), 1u);  // the second island only
  const cuv::Result fresh = cuv::unwrap(moved);
  EXPECT_EQ((r.uv - fresh.uv).cwiseAbs().maxCoeff(), 0.0);

  cuv::Options fewer = cached;
  fewer.max_iterations = 3;
  cuv::unwrap(both, fewer);
  EXPECT_EQ(cache.reused(), 1u);
}

TEST(IslandCache, HoldsNoMoreThanItsBudget) {
  const cuv::MeshInput both = two_islands_with_lines();
  cuv::IslandCache none(16);  // smaller than any island's key
  cuv::unwrap(both, with_cache(none));
  cuv::unwrap(both, with_cache(none));
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.reused(), 0u);

  // Room for all but a byte of both islands: one is dropped.
  cuv::IslandCache all;
  cuv::unwrap(both, with_cache(all));
  ASSERT_EQ(all.size(), 2u);
  cuv::IslandCache short_of_both(all.bytes() - 1);
  cuv::unwrap(both, with_cache(short_of_both));
  EXPECT_EQ(short_of_both.size(), 1u);
  EXPECT_LT(short_of_both.bytes(), all.bytes());
}

}  // namespace
}  // namespace cuv_test
