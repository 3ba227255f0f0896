#pragma once
// Polygon faces -> triangles for the solver, with the way back: which input
// face and which polygon corner every triangle corner came from.

#include "cuv/io/mesh_file.h"
#include "cuv/types.h"

#include <array>
#include <vector>

namespace cuv {

struct Triangulation {
  MatX3i triangles;                 // #T by 3 vertex indices, same orientation as the face
  std::vector<int> face_of_triangle;  // #T input face of each triangle
  /// #T: for corner k of triangle t, the index of the polygon corner it came
  /// from, in the flattened corner list (face 0's corners, then face 1's, ...).
  std::vector<std::array<int, 3>> corner_of_triangle;
};

/// Triangulates every face. Triangles stay triangles (so an all-triangle mesh
/// keeps its face indices). Larger polygons are ear-clipped in their best-fit
/// plane (Newell normal), so concave polygons get triangles of positive area
/// with the polygon's orientation; a fan is used only when ear clipping finds
/// no ear (degenerate polygons). No vertex is added.
/// \throw InputError "face 17 has 2 vertices" for a face with fewer than 3.
Triangulation triangulate(const PolygonMesh& mesh);

/// The triangles of the given input faces, in face order: what a `region`
/// constraint on polygon faces means for the solver.
/// \throw InputError "face 17 is out of range 0..11".
std::vector<int> triangles_of_faces(const Triangulation& triangulation,
                                    const std::vector<int>& faces);

/// Per-triangle-corner UVs (Result::uv, 3 rows per triangle) -> per-polygon-
/// corner UVs (one row per polygon corner, order as in write_obj). A polygon
/// lies inside one island, so all triangle corners of one polygon corner
/// carry the same UV; the first one is taken.
/// @param[in] triangle_uv  3 #T by 2
/// @param[in] corners      number of polygon corners (corner_count(mesh))
/// \throw InputError if triangle_uv does not have 3 rows per triangle.
MatX2d polygon_corner_uv(const Triangulation& triangulation, const CornerUV& triangle_uv,
                         int corners);

}  // namespace cuv
