#include "cuv/io/report_file.h"

#include "cuv/io/mesh_file.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace cuv {
namespace {

using nlohmann::json;

int input_face(const Triangulation& triangulation, int triangle) {
  if (triangle < 0 || triangle >= static_cast<int>(triangulation.face_of_triangle.size())) {
    return triangle;  // not from this triangulation: keep the solver's index
  }
  return triangulation.face_of_triangle[static_cast<size_t>(triangle)];
}

// Per island, the number of input faces and of input faces with a flip. The
// solver counts triangles; the CLI speaks in input faces, like flipped_faces.
json islands_json(const Result& result, const Triangulation& triangulation) {
  const size_t n_islands = result.islands.size();
  const bool mapped = result.island_of_face.size() == triangulation.face_of_triangle.size();
  std::vector<int> faces(n_islands, 0);
  std::vector<std::set<int>> flipped(n_islands);
  if (mapped) {
    // A face's triangles are one run (face_of_triangle is non-decreasing):
    // the face counts once in each island its run reaches (a std::set of
    // the faces took about 0.1 s at 1M, perf).
    const std::vector<int>& owner = triangulation.face_of_triangle;
    const std::vector<int>& island_of = result.island_of_face;
    for (size_t start = 0, end = 0; start < owner.size(); start = end) {
      while (end < owner.size() && owner[end] == owner[start]) ++end;
      for (size_t t = start; t < end; ++t) {
        const int island = island_of[t];
        if (island < 0 || static_cast<size_t>(island) >= n_islands) continue;
        if (std::find(island_of.begin() + start, island_of.begin() + t, island) == island_of.begin() + t)
          ++faces[island];
      }
    }
    for (int t : result.flipped_faces) {
      if (t < 0 || static_cast<size_t>(t) >= result.island_of_face.size()) continue;
      const int island = result.island_of_face[static_cast<size_t>(t)];
      if (island >= 0 && static_cast<size_t>(island) < n_islands) {
        flipped[island].insert(input_face(triangulation, t));
      }
    }
  }
  json out = json::array();
  for (size_t i = 0; i < n_islands; ++i) {
    const IslandReport& island = result.islands[i];
    out.push_back({
        {"faces", mapped ? faces[i] : island.faces},
        {"boundary_loops", island.boundary_loops},
        {"iterations", island.iterations},
        {"flipped", mapped ? static_cast<int>(flipped[i].size()) : island.flipped},
        {"stage", island.stage},
        {"refine_iterations", island.refine_iterations},
        {"energy_before", island.energy_before},
        {"energy_after", island.energy_after},
    });
  }
  return out;
}

}  // namespace

std::vector<int> flipped_input_faces(const Result& result, const Triangulation& triangulation) {
  std::vector<int> faces;
  faces.reserve(result.flipped_faces.size());
  for (int t : result.flipped_faces) faces.push_back(input_face(triangulation, t));
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

json report_json(const Result& result, const Triangulation& triangulation, int n_faces,
                 int n_vertices) {
  json timings = json::object();
  for (const auto& [stage, seconds] : result.timings) timings[stage] = seconds;
  json constraints = json::array();
  for (const ConstraintReport& c : result.constraints) {
    constraints.push_back({{"type", c.type}, {"residual", c.residual}, {"satisfied", c.satisfied}});
  }
  return {
      {"islands", islands_json(result, triangulation)},
      {"flipped_faces", flipped_input_faces(result, triangulation)},
      {"iterations", result.iterations},
      {"constraints", constraints},
      {"distortion",
       {{"conformal", result.distortion.conformal}, {"isometric", result.distortion.isometric}}},
      {"timings", timings},
      {"faces", n_faces},
      {"triangles", static_cast<int>(triangulation.triangles.rows())},
      {"vertices", n_vertices},
  };
}

void write_report(const std::string& path, const json& report) {
  // dump() before opening the file: a serialisation error leaves nothing behind.
  const std::string text = report.dump(2) + "\n";
  write_file_atomically(path, [&](std::FILE* out) { std::fwrite(text.data(), 1, text.size(), out); });
}

}  // namespace cuv
