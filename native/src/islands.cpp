#include "cuv/islands.h"

#include <string>
#include <unordered_map>
#include <unordered_set>

#include "cuv/edge_key.h"
#include "cuv/errors.h"
#include "cuv/union_find.h"

namespace cuv {
namespace {

int corner_of(const MatX3i& F, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (F(f, k) == v) return 3 * f + k;
  return -1;
}

}  // namespace

std::string describe_island(const Island& island) {
  return "island " + std::to_string(island.index) + " (" +
         std::to_string(island.triangles.size()) + " faces, e.g. face " +
         std::to_string(island.triangles.front()) + ")";
}

std::vector<Island> cut_along_seams(const MeshInput& input) {
  const MatX3i& F = input.triangles;
  const int m = static_cast<int>(F.rows());

  std::unordered_set<EdgeKey, EdgeKeyHash> seams;
  for (Eigen::Index s = 0; s < input.seams.rows(); ++s)
    seams.insert(EdgeKey(input.seams(s, 0), input.seams(s, 1)));

  std::unordered_map<EdgeKey, std::vector<int>, EdgeKeyHash> edge_faces;
  edge_faces.reserve(2 * m);
  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) edge_faces[EdgeKey(F(f, k), F(f, (k + 1) % 3))].push_back(f);

  // Glue faces and their corners across every non-seam interior edge.
  UnionFind faces(m), corners(3 * m);
  for (const auto& [edge, list] : edge_faces) {
    if (list.size() != 2 || seams.count(edge)) continue;
    const int f = list[0], g = list[1];
    faces.unite(f, g);
    corners.unite(corner_of(F, f, edge.a), corner_of(F, g, edge.a));
    corners.unite(corner_of(F, f, edge.b), corner_of(F, g, edge.b));
  }

  std::vector<Island> islands;
  std::unordered_map<int, int> island_of_root;
  std::unordered_map<int, int> vertex_of_root;  // corner root -> island vertex
  for (int f = 0; f < m; ++f) {
    auto [it, fresh] = island_of_root.emplace(faces.find(f), static_cast<int>(islands.size()));
    if (fresh) {
      islands.emplace_back();
      islands.back().index = it->second;
    }
    Island& island = islands[it->second];
    std::array<int, 3> cv{};
    for (int k = 0; k < 3; ++k) {
      auto [vit, new_vertex] =
          vertex_of_root.emplace(corners.find(3 * f + k), static_cast<int>(island.source_vertex.size()));
      if (new_vertex) island.source_vertex.push_back(F(f, k));
      cv[k] = vit->second;
    }
    island.triangles.push_back(f);
    island.corner_vertex.push_back(cv);
  }

  for (Island& island : islands) {
    TriMesh& mesh = island.mesh;
    mesh.reserve(island.source_vertex.size(), 3 * island.triangles.size(), island.triangles.size());
    for (int v : island.source_vertex) {
      const auto p = input.vertices.row(v);
      mesh.add_vertex(TriMesh::Point(p(0), p(1), p(2)));
    }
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
  return islands;
}

}  // namespace cuv
