// The edge table's order, which validation and the seam cutting rely on:
// groups by key, and inside a group the uses by face.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "cuv/edge_table.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

TEST(EdgeTable, UsesAreByKeyThenFaceAsOneSortWouldPutThem) {
  // a grid, plus random triangles over its vertices (non-manifold edges,
  // repeated uses of one edge by many faces, both directions)
  cuv::MeshInput in = grid(6);
  std::mt19937 random(7);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(in.vertices.rows()) - 1);
  const Eigen::Index grid_faces = in.triangles.rows();
  in.triangles.conservativeResize(grid_faces + 200, 3);
  for (Eigen::Index f = grid_faces; f < in.triangles.rows(); ++f) {
    int a = vertex(random), b = vertex(random), c = vertex(random);
    while (b == a) b = vertex(random);
    while (c == a || c == b) c = vertex(random);
    in.triangles.row(f) << a, b, c;
  }
  const cuv::EdgeTable table(in.triangles);

  std::vector<std::tuple<uint64_t, int, int>> expected;  // key, face, corner
  for (Eigen::Index f = 0; f < in.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      expected.emplace_back(cuv::edge_key(in.triangles(f, k), in.triangles(f, (k + 1) % 3)), static_cast<int>(f), k);
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(table.uses().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const cuv::EdgeUse& use = table.uses()[i];
    EXPECT_EQ(std::make_tuple(use.key, use.face, use.corner), expected[i]) << "use " << i;
    EXPECT_EQ(use.forward, in.triangles(use.face, use.corner) < in.triangles(use.face, (use.corner + 1) % 3));
  }
  size_t covered = 0;
  for (size_t g = 0; g < table.groups().size(); ++g) {
    const auto [begin, end] = table.groups()[g];
    EXPECT_EQ(begin, covered);
    for (size_t i = begin; i < end; ++i) EXPECT_EQ(table.uses()[i].key, table.uses()[begin].key);
    if (g > 0) EXPECT_LT(table.uses()[table.groups()[g - 1].first].key, table.uses()[begin].key);
    EXPECT_EQ(table.find(table.uses()[begin].key), static_cast<long>(g));
    covered = end;
  }
  EXPECT_EQ(covered, expected.size());
}

}  // namespace
}  // namespace cuv_test
