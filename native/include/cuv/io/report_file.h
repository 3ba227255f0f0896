#pragma once
// The JSON report of the CLI (`--report`): the keys of the Python module's
// dict (design.md, "Report"), stated in terms of the INPUT polygon faces.

#include "cuv/result.h"
#include "cuv/triangulate.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace cuv {

/// Report keys:
///   islands        [{faces, boundary_loops, iterations, flipped}, ...]; faces
///                  and flipped count input faces (polygons) of the island
///   flipped_faces  sorted input face indices with a flipped triangle
///   iterations
///   constraints    [{type, residual, satisfied}], one per input constraint
///   distortion     {conformal, isometric}
///   timings        {stage: seconds}
///   faces, triangles, vertices   sizes of the input and of its triangulation
/// @param[in] result         the solver's result for triangulation.triangles
/// @param[in] triangulation  maps triangles back to input faces
/// @param[in] n_faces        face count of the input (polygons)
/// @param[in] n_vertices     vertex count of the input
nlohmann::json report_json(const Result& result, const Triangulation& triangulation,
                           int n_faces, int n_vertices);

/// Sorted, deduplicated input faces that contain a flipped triangle.
std::vector<int> flipped_input_faces(const Result& result, const Triangulation& triangulation);

/// Writes `report` (indented) atomically, as write_obj does.
/// \throw InputError naming `path` when it cannot be written.
void write_report(const std::string& path, const nlohmann::json& report);

}  // namespace cuv
