#pragma once
// Maximal chains of a graph given by its edges' vertex pairs, for the
// add-on's tag mapping: its sharp chains, and their sides in the cut mesh
// (cut.py walks them in Python where this module is not at hand). On
// meshes with 1000-5000 sharp chains (cheese, b9_mesh, femur) the tag
// mapping took 0.1-0.3 s, a third of it less with this.

#include <array>
#include <cstdint>
#include <vector>

namespace cuv {

// Chain c: nodes[node_start[c] .. node_start[c + 1]) (a loop does not repeat
// its first) and edges[edge_start[c] .. edge_start[c + 1]) by id, edge i
// joining nodes i and i + 1 (mod the count for a loop).
struct EdgeChains {
  std::vector<int64_t> nodes, node_start{0};
  std::vector<int64_t> edges, edge_start{0};
  std::vector<char> closed;
  std::vector<int64_t> kind;         // the class of the chain's edges
  std::vector<int64_t> group_start;  // group g's chains: group_start[g] .. group_start[g + 1]
};

// Chains end at branch and end vertices (degree other than 2) and where the
// edge class (`kinds`, empty: all one) changes; what is left are closed
// loops. Each group of edges, edges [bounds[g], bounds[g + 1]), is split on
// its own. The order is the add-on's (cut.py): from each end vertex in
// increasing order, its edges in id order; then the loops, each from the
// smaller vertex of its first edge.
EdgeChains split_chains(const std::vector<std::array<int64_t, 2>>& pairs, const std::vector<int64_t>& kinds,
                        const std::vector<int64_t>& bounds);

}  // namespace cuv
