#include "cuv/islands.h"

#include <algorithm>
#include <array>
#include <string>
#include <utility>

#include "cuv/errors.h"
#include "cuv/union_find.h"

namespace cuv {

std::string describe_island(const Island& island) {
  return "island " + std::to_string(island.index) + " (" +
         std::to_string(island.triangles.size()) + " faces, e.g. face " +
         std::to_string(island.triangles.front()) + ")";
}

std::vector<Island> cut_along_seams(const MeshInput& input) {
  return cut_along_seams(input, EdgeTable(input.triangles));
}

std::vector<Island> cut_along_seams(const MeshInput& input, const EdgeTable& edges) {
  std::vector<Island> islands = partition_along_seams(input, edges);
  for (Island& island : islands) build_island_mesh(island, island_points(island, input.vertices));
  return islands;
}

std::vector<OpenMesh::Vec3d> island_points(const Island& island, const MatX3d& vertices) {
  std::vector<OpenMesh::Vec3d> points;
  points.reserve(island.source_vertex.size());
  for (int v : island.source_vertex) points.emplace_back(vertices(v, 0), vertices(v, 1), vertices(v, 2));
  return points;
}

std::vector<Island> partition_along_seams(const MeshInput& input, const EdgeTable& edges) {
  const MatX3i& F = input.triangles;
  const int m = static_cast<int>(F.rows());
  const std::vector<uint64_t> seams = seam_keys(input.seams);

  // Glue faces and their corners across every non-seam interior edge; the
  // two sides (3 f + corner) then share the edge in the island, as do those
  // of a seam glued at both ends (below).
  UnionFind faces(m), corners(3 * m);
  std::vector<int> twin(static_cast<size_t>(3 * m), -1);
  auto pair_sides = [&](const EdgeUse& x, const EdgeUse& y) {
    if (x.forward == y.forward) return;  // (validate_input names such faces)
    twin[3 * x.face + x.corner] = 3 * y.face + y.corner;
    twin[3 * y.face + y.corner] = 3 * x.face + x.corner;
  };
  for (const auto& [begin, end] : edges.groups()) {
    if (end - begin != 2) continue;
    const EdgeUse& x = edges.uses()[begin];
    const EdgeUse& y = edges.uses()[begin + 1];
    if (std::binary_search(seams.begin(), seams.end(), x.key)) continue;
    faces.unite(x.face, y.face);
    for (const auto& [p, q] : corners_across(x, y)) corners.unite(p, q);
    pair_sides(x, y);
  }

  std::vector<Island> islands;
  std::vector<int> island_face(static_cast<size_t>(m), -1);          // face -> its index in its island
  std::vector<int> island_of_root(static_cast<size_t>(m), -1);       // face root -> island
  std::vector<int> vertex_of_root(static_cast<size_t>(3 * m), -1);   // corner root -> island vertex
  for (int f = 0; f < m; ++f) {
    int& island_index = island_of_root[faces.find(f)];
    if (island_index < 0) {
      island_index = static_cast<int>(islands.size());
      islands.emplace_back();
      islands.back().index = island_index;
    }
    Island& island = islands[island_index];
    std::array<int, 3> cv{};
    for (int k = 0; k < 3; ++k) {
      int& vertex = vertex_of_root[corners.find(3 * f + k)];
      if (vertex < 0) {
        vertex = static_cast<int>(island.source_vertex.size());
        island.source_vertex.push_back(F(f, k));
      }
      cv[k] = vertex;
    }
    island_face[f] = static_cast<int>(island.triangles.size());
    island.triangles.push_back(f);
    island.corner_vertex.push_back(cv);
  }

  // A seam edge whose two ends both stay glued (no other seam or border at
  // either end) opens nothing: the error for a closed island names it.
  for (Eigen::Index s = 0; s < input.seams.rows(); ++s) {
    const long g = edges.find(edge_key(input.seams(s, 0), input.seams(s, 1)));
    if (g < 0 || edges.groups()[g].second - edges.groups()[g].first != 2) continue;
    const EdgeUse& x = edges.uses()[edges.groups()[g].first];
    const EdgeUse& y = edges.uses()[edges.groups()[g].first + 1];
    const auto pairs = corners_across(x, y);
    if (corners.find(pairs[0].first) != corners.find(pairs[0].second) ||
        corners.find(pairs[1].first) != corners.find(pairs[1].second))
      continue;
    islands[island_of_root[faces.find(x.face)]].idle_seams.push_back(
        {static_cast<int>(s), input.seams(s, 0), input.seams(s, 1)});
    pair_sides(x, y);
  }

  // The twins in each island's own numbering of its faces.
  for (Island& island : islands) {
    island.twin_side.assign(3 * island.triangles.size(), -1);
    for (size_t k = 0; k < island.triangles.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        const int t = twin[3 * island.triangles[k] + i];
        if (t >= 0) island.twin_side[3 * k + i] = 3 * island_face[t / 3] + t % 3;
      }
  }
  return islands;
}

// OpenMesh's kernel calls in add_face's order: a face's sides get their
// halfedges in turn, a new edge where the twin side comes later (or there is
// none), so the edges are numbered as add_face numbers them; a vertex's
// halfedge is its border halfedge, or inside the island its halfedge in its
// last face, where add_face leaves it. add_face looked up every side's edge
// around its vertex: 24 of bunny00's 40 ms of islands, now 7.5 ms.
void build_island_mesh(Island& island, const std::vector<OpenMesh::Vec3d>& points) {
  using Halfedge = TriMesh::HalfedgeHandle;
  TriMesh& mesh = island.mesh;
  const size_t m = island.triangles.size();
  mesh.reserve(points.size(), 3 * m, m);
  for (const OpenMesh::Vec3d& p : points) mesh.add_vertex(p);
  std::vector<Halfedge> side(3 * m);
  for (size_t k = 0; k < m; ++k) {
    const auto& cv = island.corner_vertex[k];
    for (int i = 0; i < 3; ++i) {
      const size_t s = 3 * k + i;
      const int twin = island.twin_side[s];
      side[s] = twin >= 0 && static_cast<size_t>(twin) < s
                    ? mesh.opposite_halfedge_handle(side[twin])
                    : mesh.new_edge(mesh.vertex_handle(cv[i]), mesh.vertex_handle(cv[(i + 1) % 3]));
    }
    const auto fh = mesh.new_face();
    mesh.set_halfedge_handle(fh, side[3 * k + 2]);  // as add_face: its last side, c -> a
    for (int i = 0; i < 3; ++i) {
      mesh.set_face_handle(side[3 * k + i], fh);
      mesh.set_next_halfedge_handle(side[3 * k + i], side[3 * k + (i + 1) % 3]);
      mesh.set_halfedge_handle(mesh.vertex_handle(cv[i]), side[3 * k + i]);
    }
  }
  // The border: each border vertex starts one border halfedge (two would
  // make it non-manifold), which follows the one that ends there.
  std::vector<Halfedge> border_from(points.size());
  for (size_t s = 0; s < 3 * m; ++s) {
    if (island.twin_side[s] >= 0) continue;
    const Halfedge b = mesh.opposite_halfedge_handle(side[s]);
    const auto v = mesh.from_vertex_handle(b);
    if (border_from[v.idx()].is_valid())
      throw InputError("face " + std::to_string(island.triangles[s / 3]) +
                       " cannot be joined to its neighbours (non-manifold vertex)");
    border_from[v.idx()] = b;
    mesh.set_halfedge_handle(v, b);
  }
  for (size_t s = 0; s < 3 * m; ++s) {
    if (island.twin_side[s] >= 0) continue;
    const Halfedge b = mesh.opposite_halfedge_handle(side[s]);
    mesh.set_next_halfedge_handle(b, border_from[mesh.to_vertex_handle(b).idx()]);
  }
}

}  // namespace cuv
