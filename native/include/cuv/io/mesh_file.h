#pragma once
// Mesh files for the CLI: OBJ / OFF / PLY in, OBJ with per-corner UVs out.
// Faces stay polygons here; cuv/triangulate.h makes triangles for the solver.

#include "cuv/types.h"

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace cuv {

/// A polygon mesh exactly as stored in the file: vertices and faces in file
/// order, no face dropped, merged or re-oriented.
struct PolygonMesh {
  MatX3d vertices;                       // #V by 3 positions
  std::vector<std::vector<int>> faces;   // #F vertex index lists (0-based)
};

/// Reads an .obj, .off or .ply file (extension decides, case-insensitive).
/// Every format is read by our own readers (cuv/io/mesh_readers.h), not by
/// OpenMesh's:
/// - they parse coordinates as 32-bit floats (a mesh at 1e12 loses its
///   shape); ours read doubles;
/// - they stop at "nan" / "inf" and read the rest as garbage; ours keep the
///   non-finite value, so validation names the vertex as the library does;
/// - the OBJ reader drops faces with repeated vertices (shifting every later
///   face index) and Debian's build aborts on an assertion for a reference
///   like "/146"; ours report the face and its line;
/// - the OFF reader trusts the counts in the file: a face of 2^29 vertices
///   in a 71-byte file took 2 GB; ours check every count against the bytes
///   left (both found by tests/fuzz).
///
/// Safe to call from several threads.
/// \throw InputError "PATH: ..." (missing file, unknown extension,
///        unparsable file, a face vertex index out of range).
PolygonMesh read_mesh(const std::string& path);

/// Number of polygon corners (sum of face sizes).
int corner_count(const PolygonMesh& mesh);

/// Writes `mesh` as OBJ: the `v` lines in vertex order, one `vt` per polygon
/// corner, and `f v/vt ...` per face in face order (polygons stay polygons).
/// @param[in] corner_uv  #corners by 2; row c is the UV of polygon corner c,
///                       corners numbered face by face (face 0's corners,
///                       then face 1's, ...).
/// The file is written next to `path` under a temporary name and renamed, so
/// there is never a partial file at `path`.
/// \throw InputError if corner_uv has the wrong size or the file cannot be
///        written (the message names the path and the system error).
void write_obj(const std::string& path, const PolygonMesh& mesh, const MatX2d& corner_uv);

/// Runs `write` on a temporary file in the directory of `path`, then renames
/// it to `path` (atomic on POSIX). On any failure the temporary file is
/// removed and `path` is untouched. Shared by the OBJ and report writers.
/// \throw InputError naming `path` when the file cannot be created or written.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::FILE*)>& write);

}  // namespace cuv
