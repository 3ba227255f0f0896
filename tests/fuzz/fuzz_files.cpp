// libFuzzer harness: the CLI's whole path on file bytes. The input is a mesh
// file (OBJ, OFF or PLY, told apart by its first bytes like a user's file
// by its extension), optionally followed by a line "#CASE" and a constraint
// file. Read, triangulated, constraints parsed and mapped, then unwrapped.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "cuv/io/constraint_file.h"
#include "cuv/io/constraints_json.h"
#include "cuv/io/mesh_file.h"
#include "cuv/triangulate.h"
#include "fuzz_common.h"

namespace {

std::string scratch(const char* ext) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/cuv-fuzz-XXXXXX";
    const char* d = mkdtemp(tmpl);
    return std::string(d ? d : "/tmp");
  }();
  return dir + "/input." + ext;
}

void write(const std::string& path, const char* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 16)) return 0;  // big files only slow the search down
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = text.find("\n#CASE\n");
  const std::string mesh_text = text.substr(0, split);
  const char* ext = mesh_text.rfind("ply", 0) == 0 ? "ply"
                    : mesh_text.find("OFF") != std::string::npos && mesh_text.find("OFF") < 6 ? "off"
                                                                                               : "obj";
  const std::string mesh_path = scratch(ext);
  write(mesh_path, mesh_text.data(), mesh_text.size());
  cuv::MeshInput input;
  cuv_fuzz::expect_result_or_error(nullptr, [&] {
    const cuv::PolygonMesh mesh = cuv::read_mesh(mesh_path);
    cuv::CaseFile file;
    if (split != std::string::npos) {
      const std::string case_path = scratch("json");
      write(case_path, text.data() + split + 7, size - split - 7);
      file = cuv::read_case_file(case_path);
    }
    const cuv::Triangulation tri = cuv::triangulate(mesh);
    input.vertices = mesh.vertices;
    input.triangles = tri.triangles;
    input.seams = file.seams;
    input.constraints = cuv::constraints_from_json(file.constraints);
    for (auto& c : input.constraints)
      if (c.type == cuv::ConstraintType::Region) c.faces = cuv::triangles_of_faces(tri, c.faces);
    cuv::Options options = file.options;
    options.max_iterations = std::min(options.max_iterations, 4);  // keep each run short
    options.threads = 1;
    const cuv::Result r = cuv::unwrap(input, options);
    if (r.uv.rows() != 3 * tri.triangles.rows()) cuv_fuzz::finding("wrong number of UVs");
    cuv::polygon_corner_uv(tri, r.uv, cuv::corner_count(mesh));
    return r;
  });
  return 0;
}
