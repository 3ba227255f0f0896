#pragma once
// Our own readers for OBJ, OFF and PLY (ASCII and binary), used by
// read_mesh() instead of OpenMesh's: those parse coordinates as 32-bit floats
// (a mesh at 1e12, or a vertex 1e-3 away from one at 1e6, comes back
// rounded), and stop at the first "nan" or "inf" and then read the rest of the
// file as garbage. These read every coordinate as a double (non-finite
// values are kept, for validation to name the vertex), keep every face as
// written, in file order, and report a malformed file with its line.

#include <string>

#include "cuv/io/mesh_file.h"

namespace cuv {

/// OFF, ASCII or binary ("OFF BINARY": little-endian, as OpenMesh writes
/// it; its coordinates are float32 by definition). `text` is the whole file.
/// \throw InputError "PATH: ..." for a malformed file.
PolygonMesh read_off(const std::string& path, const std::string& text);

/// PLY in any of its three encodings; the "vertex" element's x, y, z of any
/// numeric type and the "face" element's vertex_indices (or vertex_index)
/// list. Other elements and properties are skipped.
/// \throw InputError "PATH: ..." for a malformed file.
PolygonMesh read_ply(const std::string& path, const std::string& text);

/// OBJ: `v` lines (x y z, as doubles) and `f` lines (v, v/vt, v//vn or
/// v/vt/vn references, 1-based or negative = relative); every other line is
/// ignored. OpenMesh's OBJ reader is not used: it drops faces that repeat a
/// vertex (shifting every later face index), skips `v` lines it cannot parse
/// as floats, and Debian's build aborts on an assertion for a reference such
/// as "/146" (found by tests/fuzz).
/// \throw InputError "PATH: face 3 (line 9) ..." for a malformed face.
PolygonMesh read_obj(const std::string& path, const std::string& text);

}  // namespace cuv
