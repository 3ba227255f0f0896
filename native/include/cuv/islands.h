#pragma once
// Cutting along seams: the triangles connected across non-seam edges form an
// island, and each island gets its own OpenMesh mesh whose vertices are the
// corners glued together (a vertex on a seam appears once per side).

#include <array>
#include <vector>

#include "cuv/edge_table.h"
#include "cuv/mesh.h"
#include "cuv/unwrap.h"

namespace cuv {

struct Island {
  int index = 0;
  std::vector<int> triangles;                 // island face k = input triangle triangles[k]
  std::vector<int> source_vertex;             // island vertex -> input vertex
  std::vector<std::array<int, 3>> corner_vertex;  // island vertex of each corner of face k
  // The side the island's side 3 k + i (corner i -> i + 1 of face k) shares
  // its edge with, or -1 where the edge is the island's border (a seam that
  // opens, or the mesh's border).
  std::vector<int> twin_side;
  TriMesh mesh;                               // face k has handle k, vertex i has handle i
  std::vector<std::array<int, 3>> idle_seams;  // {seam, a, b}: input seams inside it that open nothing
};

// Assumes validate_input() passed; `edges` is the table it returned.
std::vector<Island> cut_along_seams(const MeshInput& input, const EdgeTable& edges);
std::vector<Island> cut_along_seams(const MeshInput& input);  // builds the table itself

// cut_along_seams in two parts: the islands without their meshes, then an
// island's mesh on positions of its own (points[i] for island vertex i;
// InputError naming the face where a vertex cannot join its faces). The
// mesh is the one OpenMesh's add_face builds from the faces in order, handle
// for handle, made from twin_side without looking up any edge.
std::vector<Island> partition_along_seams(const MeshInput& input, const EdgeTable& edges);
void build_island_mesh(Island& island, const std::vector<OpenMesh::Vec3d>& points);
// The island's vertex positions in the input (`vertices`: the input's).
std::vector<OpenMesh::Vec3d> island_points(const Island& island, const MatX3d& vertices);

// "island 3 (12 faces, e.g. face 40)": how errors name an island.
std::string describe_island(const Island& island);

}  // namespace cuv
