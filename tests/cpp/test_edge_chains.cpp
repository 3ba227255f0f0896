// The add-on's chain walk (cuv/edge_chains.h): chains end at branches, at
// ends and where the edge class changes; loops are left; groups apart.
#include <gtest/gtest.h>

#include <vector>

#include "cuv/edge_chains.h"

namespace {

using Nodes = std::vector<int64_t>;

Nodes nodes_of(const cuv::EdgeChains& c, size_t k) {
  return Nodes(c.nodes.begin() + c.node_start[k], c.nodes.begin() + c.node_start[k + 1]);
}

Nodes edges_of(const cuv::EdgeChains& c, size_t k) {
  return Nodes(c.edges.begin() + c.edge_start[k], c.edges.begin() + c.edge_start[k + 1]);
}

TEST(EdgeChains, SplitAtBranchesAndClassChangesLoopsLeft) {
  // a T (0-1-2-3 with 1-4), a square loop 5-6-7-8, and a path 9-10-11 whose
  // second edge is of another class
  const std::vector<std::array<int64_t, 2>> pairs = {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {5, 6},
                                                     {6, 7}, {7, 8}, {8, 5}, {9, 10}, {10, 11}};
  const std::vector<int64_t> kinds = {1, 1, 1, 1, 1, 1, 1, 1, 1, 2};
  const cuv::EdgeChains c = cuv::split_chains(pairs, kinds, {0, 10});
  ASSERT_EQ(c.closed.size(), 6u);
  // from the end vertices in order (0, 1, 3, 4, 9, 10, 11), then the loop
  const std::vector<Nodes> nodes = {{0, 1}, {1, 2, 3}, {1, 4}, {9, 10}, {10, 11}, {5, 6, 7, 8}};
  const std::vector<Nodes> edges = {{0}, {1, 2}, {3}, {8}, {9}, {4, 5, 6, 7}};
  for (size_t k = 0; k < nodes.size(); ++k) {
    EXPECT_EQ(nodes_of(c, k), nodes[k]) << k;
    EXPECT_EQ(edges_of(c, k), edges[k]) << k;
    EXPECT_EQ(bool(c.closed[k]), k == 5) << k;
  }
  EXPECT_EQ(c.kind, (std::vector<int64_t>{1, 1, 1, 1, 2, 1}));
}

TEST(EdgeChains, EachGroupIsSplitOnItsOwn) {
  // one path 0-1-2 in two groups: 0-1 and 1-2 meet at 1 only across groups
  const cuv::EdgeChains c = cuv::split_chains({{0, 1}, {1, 2}}, {}, {0, 1, 2});
  ASSERT_EQ(c.group_start, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(nodes_of(c, 0), (Nodes{0, 1}));
  EXPECT_EQ(nodes_of(c, 1), (Nodes{1, 2}));
  EXPECT_EQ(edges_of(c, 1), (Nodes{1}));
}

}  // namespace
