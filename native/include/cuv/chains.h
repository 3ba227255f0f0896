#pragma once
// Finding a constraint's chain (input vertex indices along mesh edges) in the
// islands: each realisation is a "side", a run of island halfedges. A chain
// inside an island has one side; a chain along a seam has one per side of it.

#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cuv/constraints.h"
#include "cuv/edge_key.h"
#include "cuv/islands.h"

namespace cuv {

// Input edge -> every island halfedge lying on it: (island, halfedge), for
// the edges between two vertices the constraints name (their chains' and
// angles' vertices): all that the lookups below need. (Indexing every edge
// took 0.03 s of a 75k-face mesh, twice per unwrap: lowering the
// constraints, then measuring them.)
using EdgeIndex =
    std::unordered_map<EdgeKey, std::vector<std::pair<int, TriMesh::HalfedgeHandle>>, EdgeKeyHash>;
EdgeIndex index_constraint_edges(const std::vector<Island>& islands,
                                 const std::vector<Constraint>& constraints, int n_vertices);

struct ChainSide {
  int island = -1;
  std::vector<TriMesh::HalfedgeHandle> halfedges;  // vertex k -> vertex k+1 (closed: back to 0)
};

// Every side of the chain; `name` starts the InputError messages (a chain
// that does not follow mesh edges, repeats a vertex, or crosses a seam).
std::vector<ChainSide> find_chain_sides(const std::vector<Island>& islands,
                                        const EdgeIndex& index, const std::vector<int>& chain,
                                        bool closed, const std::string& name);

// The island halfedges of one directed input edge a -> b (one per side).
std::vector<std::pair<int, TriMesh::HalfedgeHandle>> find_directed_edge(
    const std::vector<Island>& islands, const EdgeIndex& index, int a, int b);

}  // namespace cuv
