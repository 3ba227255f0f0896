#include "cuv/homology.h"

#include <string>

#include "cuv/errors.h"

namespace cuv {
namespace {

double loop_length(const TriMesh& mesh, const std::vector<TriMesh::HalfedgeHandle>& loop) {
  double length = 0;
  for (auto h : loop) length += mesh.calc_edge_length(h);
  return length;
}

}  // namespace

Topology analyse_topology(const Island& island) {
  const TriMesh& mesh = island.mesh;
  Topology topo;
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || seen[h.idx()]) continue;
    std::vector<TriMesh::HalfedgeHandle> loop;
    for (auto g = h; !seen[g.idx()]; g = mesh.next_halfedge_handle(g)) {
      seen[g.idx()] = 1;
      loop.push_back(g);
    }
    topo.loops.push_back(std::move(loop));
  }
  topo.euler_characteristic = static_cast<int>(mesh.n_vertices()) -
                              static_cast<int>(mesh.n_edges()) +
                              static_cast<int>(mesh.n_faces());
  const int b = static_cast<int>(topo.loops.size());
  topo.genus = (2 - b - topo.euler_characteristic) / 2;

  if (b == 0) {
    std::string idle;
    if (!island.idle_seams.empty()) {
      const auto& [s, a, b] = island.idle_seams.front();
      idle = " (seam " + std::to_string(s) + " (" + std::to_string(a) + ", " + std::to_string(b) + ") opens nothing: a single seam edge with no seam or border at "
             "either end; a cut needs a path of at least two edges)";
    }
    throw InputError(describe_island(island) + " has no boundary" + idle +
                     ": mark seams to cut the closed surface open");
  }
  if (topo.genus > 0) {
    throw InputError(describe_island(island) + " has " + std::to_string(topo.genus) +
                     " handle(s) and cannot lie flat: mark seams that cut through each handle");
  }
  double longest = -1;
  for (int i = 0; i < b; ++i) {
    const double length = loop_length(mesh, topo.loops[i]);
    if (length > longest) {
      longest = length;
      topo.outer_loop = i;
    }
  }
  return topo;
}

}  // namespace cuv
