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

  // Glue faces and their corners across every non-seam interior edge.
  UnionFind faces(m), corners(3 * m);
  for (const auto& [begin, end] : edges.groups()) {
    if (end - begin != 2) continue;
    const EdgeUse& x = edges.uses()[begin];
    const EdgeUse& y = edges.uses()[begin + 1];
    if (std::binary_search(seams.begin(), seams.end(), x.key)) continue;
    faces.unite(x.face, y.face);
    for (const auto& [p, q] : corners_across(x, y)) corners.unite(p, q);
  }

  std::vector<Island> islands;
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
    if (corners.find(pairs[0].first) == corners.find(pairs[0].second) &&
        corners.find(pairs[1].first) == corners.find(pairs[1].second))
      islands[island_of_root[faces.find(x.face)]].idle_seams.push_back(
          {static_cast<int>(s), input.seams(s, 0), input.seams(s, 1)});
  }

  return islands;
}

void build_island_mesh(Island& island, const std::vector<OpenMesh::Vec3d>& points) {
  TriMesh& mesh = island.mesh;
  mesh.reserve(points.size(), 3 * island.triangles.size(), island.triangles.size());
  for (const OpenMesh::Vec3d& p : points) mesh.add_vertex(p);
  for (size_t k = 0; k < island.triangles.size(); ++k) {
    const auto& cv = island.corner_vertex[k];
    const auto fh = mesh.add_face(mesh.vertex_handle(cv[0]), mesh.vertex_handle(cv[1]),
                                  mesh.vertex_handle(cv[2]));
    if (!fh.is_valid() || fh.idx() != static_cast<int>(k)) {
      throw InputError("face " + std::to_string(island.triangles[k]) +
                       " cannot be joined to its neighbours (non-manifold vertex)");
    }
  }
}

}  // namespace cuv
