#include "cuv/chains.h"

#include <algorithm>
#include <unordered_set>

#include "cuv/errors.h"

namespace cuv {

EdgeIndex index_constraint_edges(const std::vector<Island>& islands,
                                 const std::vector<Constraint>& constraints, int n_vertices) {
  EdgeIndex index;
  if (constraints.empty()) return index;
  std::vector<char> named(static_cast<size_t>(std::max(n_vertices, 0)), 0);
  auto name = [&](int v) {  // (an index out of range is reported where it is looked up)
    if (v >= 0 && v < n_vertices) named[v] = 1;
  };
  for (const Constraint& c : constraints) {
    for (int v : c.vertices) name(v);
    if (c.type == ConstraintType::Angle)
      for (const auto& e : c.edges) name(e[0]), name(e[1]);
  }
  for (const Island& island : islands) {
    const TriMesh& mesh = island.mesh;
    for (auto h : mesh.halfedges()) {
      const int a = island.source_vertex[mesh.from_vertex_handle(h).idx()];
      const int b = island.source_vertex[mesh.to_vertex_handle(h).idx()];
      if (named[a] && named[b]) index[EdgeKey(a, b)].push_back({island.index, h});
    }
  }
  return index;
}

std::vector<std::pair<int, TriMesh::HalfedgeHandle>> find_directed_edge(
    const std::vector<Island>& islands, const EdgeIndex& index, int a, int b) {
  std::vector<std::pair<int, TriMesh::HalfedgeHandle>> out;
  const auto it = index.find(EdgeKey(a, b));
  if (it == index.end()) return out;
  for (const auto& [i, h] : it->second)
    if (islands[i].source_vertex[islands[i].mesh.from_vertex_handle(h).idx()] == a)
      out.push_back({i, h});
  return out;
}

std::vector<ChainSide> find_chain_sides(const std::vector<Island>& islands,
                                        const EdgeIndex& index, const std::vector<int>& chain,
                                        bool closed, const std::string& name) {
  std::unordered_set<int> seen;
  for (int v : chain)
    if (!seen.insert(v).second)
      throw InputError(name + ": vertex " + std::to_string(v) + " appears twice in the chain");
  const size_t n_edges = closed ? chain.size() : chain.size() - 1;
  auto vertex_at = [&](size_t k) { return chain[k % chain.size()]; };
  for (size_t k = 0; k < n_edges; ++k) {
    if (!index.count(EdgeKey(vertex_at(k), vertex_at(k + 1)))) {
      throw InputError(name + ": vertices " + std::to_string(vertex_at(k)) + " and " +
                       std::to_string(vertex_at(k + 1)) +
                       (closed && k + 1 == chain.size() ? " (closing the loop)" : "") +
                       " are not joined by a mesh edge");
    }
  }

  std::vector<ChainSide> sides;
  for (const auto& [island, first] : find_directed_edge(islands, index, chain[0], chain[1])) {
    const TriMesh& mesh = islands[island].mesh;
    const auto& source = islands[island].source_vertex;
    ChainSide side{island, {first}};
    for (size_t k = 1; k < n_edges; ++k) {
      const auto at = mesh.to_vertex_handle(side.halfedges.back());
      TriMesh::HalfedgeHandle next;
      for (auto h : mesh.voh_range(at))
        if (source[mesh.to_vertex_handle(h).idx()] == vertex_at(k + 1)) next = h;
      if (!next.is_valid()) {
        throw InputError(name + ": the chain crosses a seam at vertex " +
                         std::to_string(vertex_at(k)) + "; split it there");
      }
      side.halfedges.push_back(next);
    }
    if (closed && mesh.to_vertex_handle(side.halfedges.back()) != mesh.from_vertex_handle(first)) {
      throw InputError(name + ": the loop crosses a seam at vertex " + std::to_string(chain[0]));
    }
    sides.push_back(std::move(side));
  }
  return sides;
}

}  // namespace cuv
