// The add-on's cut along seams (cuv/corner_cut.h): the same islands and UV
// vertices as the solver's own cut, numbered as the add-on expects, and the
// non-manifold cases the add-on leaves for the solver to name.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "cuv/corner_cut.h"
#include "cuv/edge_table.h"
#include "cuv/islands.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

cuv::CornerCut cut(const cuv::MeshInput& in) { return cuv::cut_corners(in.triangles, cuv::seam_keys(in.seams)); }

// Labels are numbered in the order of each label's first (smallest) member.
bool numbered_by_first_member(const std::vector<int64_t>& labels) {
  int64_t next = 0;
  for (int64_t l : labels) {
    if (l > next) return false;
    if (l == next) ++next;
  }
  return true;
}

TEST(CornerCut, SameIslandsAndUvVerticesAsTheSolversCut) {
  for (const cuv::MeshInput& in : {open_tube_with_seam(6, 12), grid(5), sphere_with_hole(8, 16, 0.3)}) {
    const cuv::CornerCut c = cut(in);
    const std::vector<cuv::Island> islands = cuv::cut_along_seams(in);
    // corner -> (island, island vertex) by the solver's cut
    std::vector<std::pair<int, int>> solver(3 * in.triangles.rows());
    for (const cuv::Island& island : islands)
      for (size_t k = 0; k < island.triangles.size(); ++k)
        for (int j = 0; j < 3; ++j) solver[3 * island.triangles[k] + j] = {island.index, island.corner_vertex[k][j]};
    std::map<int64_t, std::pair<int, int>> copy_to_solver;
    std::map<std::pair<int, int>, int64_t> solver_to_copy;
    for (size_t corner = 0; corner < solver.size(); ++corner) {
      EXPECT_EQ(copy_to_solver.emplace(c.copy_of_corner[corner], solver[corner]).first->second, solver[corner]);
      EXPECT_EQ(solver_to_copy.emplace(solver[corner], c.copy_of_corner[corner]).first->second,
                c.copy_of_corner[corner]);
      EXPECT_EQ(c.island_of_triangle[corner / 3], solver[corner].first);
    }
    EXPECT_TRUE(numbered_by_first_member(c.copy_of_corner));
    EXPECT_TRUE(numbered_by_first_member(c.island_of_triangle));
  }
}

TEST(CornerCut, TheSeamOfATubeSplitsItsVerticesAndIsNotJoined) {
  const cuv::MeshInput in = open_tube_with_seam(4, 8);
  const cuv::CornerCut c = cut(in);
  const int64_t copies = *std::max_element(c.copy_of_corner.begin(), c.copy_of_corner.end()) + 1;
  EXPECT_EQ(copies, in.vertices.rows() + in.seams.rows() + 1);  // one more copy per seam vertex
  const std::vector<uint64_t> seams = cuv::seam_keys(in.seams);
  for (Eigen::Index f = 0; f < in.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const bool on_seam = std::binary_search(
          seams.begin(), seams.end(), cuv::edge_key(in.triangles(f, k), in.triangles(f, (k + 1) % 3)));
      if (on_seam) EXPECT_FALSE(c.joined_side[3 * f + k]) << "face " << f << " side " << k;
    }
}

TEST(CornerCut, SidesAreOrderedAsAStableSortByEdge) {
  const cuv::MeshInput in = grid(6);
  const cuv::CornerCut c = cut(in);
  std::vector<int64_t> expected(3 * in.triangles.rows());
  std::iota(expected.begin(), expected.end(), 0);
  auto key = [&](int64_t s) { return cuv::edge_key(in.triangles(s / 3, s % 3), in.triangles(s / 3, (s % 3 + 1) % 3)); };
  std::stable_sort(expected.begin(), expected.end(), [&](int64_t a, int64_t b) { return key(a) < key(b); });
  EXPECT_EQ(c.side_order, expected);
}

// Three triangles on the edge 0-1 (the last walking it the same way as the
// first): all three are joined, one island, and vertex 0 is one copy.
TEST(CornerCut, AnEdgeOfThreeTrianglesJoinsThemAll) {
  cuv::MatX3i F(3, 3);
  F << 0, 1, 2,  //
      1, 0, 3,   //
      0, 1, 4;
  const cuv::CornerCut c = cuv::cut_corners(F, {});
  EXPECT_EQ(c.island_of_triangle, (std::vector<int64_t>{0, 0, 0}));
  EXPECT_EQ(c.copy_of_corner[0], c.copy_of_corner[4]);  // vertex 0 in triangles 0 and 1
  EXPECT_EQ(c.copy_of_corner[0], c.copy_of_corner[6]);  // and in triangle 2
  EXPECT_TRUE(c.joined_side[0] && c.joined_side[3] && c.joined_side[6]);
  EXPECT_FALSE(c.joined_side[1] || c.joined_side[2]);
}

}  // namespace
}  // namespace cuv_test
