// The bad-input catalogue (tests/bad_input/catalogue.json, written by
// make_catalogue.py): every case through the library and through the `cuv`
// CLI. An error case must give exactly the catalogue's message from both
// (the CLI: exit 2, that one line, no output file); an unwrap case is checked
// from the UVs alone: finite, no flipped triangle, corners of a vertex equal
// across every non-seam edge, the island count and, for developable meshes,
// every edge keeping its 3D length. The Python module runs the same catalogue
// in tests/python/test_bad_input_module.py.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cuv/errors.h"
#include "cuv/io/constraint_file.h"
#include "cuv/io/constraints_json.h"
#include "cuv/io/mesh_file.h"
#include "cuv/triangulate.h"
#include "cuv/unwrap.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kDir = CUV_CATALOGUE_DIR;

json load_catalogue() {
  std::ifstream in(kDir + "/catalogue.json");
  return json::parse(in)["cases"];
}

std::vector<json> cases(bool known_bugs) {
  std::vector<json> out;
  for (const json& c : load_catalogue())
    if (c.contains("known_bug") == known_bugs) out.push_back(c);
  return out;
}

std::string case_name(const testing::TestParamInfo<json>& info) {
  std::string id = info.param["id"];
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return id;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

struct Paths {
  std::string mesh, case_file;
};

Paths paths_of(const json& c) {
  Paths p{kDir + "/" + c["mesh"].get<std::string>(), ""};
  if (c.contains("case")) p.case_file = kDir + "/" + c["case"].get<std::string>();
  return p;
}

std::string expected_message(const json& c, const Paths& p) {
  return replace_all(replace_all(c["message"].get<std::string>(), "{mesh}", p.mesh), "{case}", p.case_file);
}

// ---- checks from the UVs alone --------------------------------------------------

struct Corners {
  std::vector<std::vector<int>> faces;          // polygon vertex lists
  std::vector<std::vector<Eigen::Vector2d>> uv;  // per polygon corner
};

// Returns "" or what is wrong.
std::string check_uvs(const cuv::PolygonMesh& mesh, const Corners& out, const std::set<std::pair<int, int>>& seams,
                      bool isometric) {
  std::ostringstream problems;
  if (out.faces.size() != mesh.faces.size()) return "wrong face count";
  double extent = 0;
  for (const auto& f : out.uv)
    for (const auto& p : f) {
      if (!p.allFinite()) return "a non-finite UV";
      extent = std::max(extent, p.cwiseAbs().maxCoeff());
    }
  // flips: every triangle of the CLI's own triangulation of each polygon
  const cuv::Triangulation tri = cuv::triangulate(mesh);
  std::vector<int> first_corner(mesh.faces.size() + 1, 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) first_corner[f + 1] = first_corner[f] + int(mesh.faces[f].size());
  int flipped = 0;
  for (Eigen::Index t = 0; t < tri.triangles.rows(); ++t) {
    const int f = tri.face_of_triangle[t];
    Eigen::Vector2d q[3];
    for (int k = 0; k < 3; ++k) q[k] = out.uv[f][tri.corner_of_triangle[t][k] - first_corner[f]];
    const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
    flipped += !(area > 0);
  }
  if (flipped) problems << flipped << " flipped triangle(s); ";
  // continuity across non-seam edges shared by two faces
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> uses;  // edge -> (face, corner)
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (size_t k = 0; k < mesh.faces[f].size(); ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % mesh.faces[f].size()];
      uses[std::minmax(a, b)].push_back({int(f), int(k)});
    }
  double gap = 0;
  auto corner_of = [&](int f, int v) {
    for (size_t k = 0; k < mesh.faces[f].size(); ++k)
      if (mesh.faces[f][k] == v) return out.uv[f][k];
    return Eigen::Vector2d(1e300, 1e300);
  };
  for (const auto& [edge, list] : uses) {
    if (list.size() != 2 || seams.count(edge)) continue;
    for (int v : {edge.first, edge.second})
      gap = std::max(gap, (corner_of(list[0].first, v) - corner_of(list[1].first, v)).norm());
  }
  if (!(gap <= 1e-9 * extent)) problems << "corners disagree across an edge by " << gap << " (extent " << extent << "); ";
  if (isometric) {
    double worst = 0;
    for (size_t f = 0; f < mesh.faces.size(); ++f)
      for (size_t k = 0; k < mesh.faces[f].size(); ++k) {
        const size_t l = (k + 1) % mesh.faces[f].size();
        const double l3 = (mesh.vertices.row(mesh.faces[f][l]) - mesh.vertices.row(mesh.faces[f][k])).norm();
        const double l2 = (out.uv[f][l] - out.uv[f][k]).norm();
        worst = std::max(worst, std::abs(l2 / l3 - 1));
      }
    if (!(worst < 1e-6)) problems << "edge lengths change by up to " << worst << "; ";
  }
  return problems.str();
}

std::set<std::pair<int, int>> seam_set(const cuv::MatX2i& seams) {
  std::set<std::pair<int, int>> s;
  for (Eigen::Index i = 0; i < seams.rows(); ++i) s.insert(std::minmax(seams(i, 0), seams(i, 1)));
  return s;
}

// ---- the library ----------------------------------------------------------------

struct LibraryRun {
  std::string error;  // InputError text, or "SolverError: ..."
  cuv::Result result;
  cuv::PolygonMesh mesh;
  cuv::MatX2i seams;
};

LibraryRun run_library(const Paths& p) {
  LibraryRun run;
  run.mesh = cuv::read_mesh(p.mesh);  // must not fail: the case is not cli_only
  const cuv::CaseFile file = p.case_file.empty() ? cuv::CaseFile{} : cuv::read_case_file(p.case_file);
  run.seams = file.seams;
  try {
    cuv::MeshInput in;
    in.vertices = run.mesh.vertices;
    in.triangles = cuv::triangulate(run.mesh).triangles;
    in.seams = file.seams;
    in.constraints = cuv::constraints_from_json(file.constraints);
    run.result = cuv::unwrap(in, file.options);
  } catch (const cuv::InputError& e) {
    run.error = e.what();
  } catch (const cuv::SolverError& e) {
    run.error = std::string("SolverError: ") + e.what();
  }
  return run;
}

Corners corners_of(const cuv::PolygonMesh& mesh, const cuv::Result& r) {
  Corners c;
  c.faces = mesh.faces;
  for (size_t t = 0; t < mesh.faces.size(); ++t) {
    c.uv.emplace_back();
    for (int k = 0; k < 3; ++k) c.uv.back().push_back(r.uv.row(3 * t + k).transpose());
  }
  return c;
}

// ---- the CLI ----------------------------------------------------------------------

std::string tmp_path(const std::string& name) { return cuv_test::scratch_path("catalogue", name); }

using cuv_test::read_text;

struct CliRun {
  int status = -1;
  std::string err;
  bool wrote_output = false;
  Corners corners;
  json report;
};

CliRun run_cli(const Paths& p, const std::string& tag) {
  const std::string out = tmp_path(tag + ".obj"), report = tmp_path(tag + ".json"), err = tmp_path(tag + ".err");
  fs::remove(out);
  fs::remove(report);
  std::string command = std::string("'") + CUV_CLI_PATH + "' unwrap '" + p.mesh + "'";
  if (!p.case_file.empty()) command += " --constraints '" + p.case_file + "'";
  command += " -o '" + out + "' --report '" + report + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  CliRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.err = read_text(err);
  run.wrote_output = fs::exists(out);
  if (run.status != 0 || !run.wrote_output) return run;
  const cuv_test::ObjFile obj = cuv_test::read_obj(out);
  for (const auto& face : obj.faces) {
    run.corners.faces.emplace_back();
    run.corners.uv.emplace_back();
    for (const auto& [v, vt] : face) {
      run.corners.faces.back().push_back(v);
      run.corners.uv.back().push_back(obj.vt.at(static_cast<size_t>(vt)));
    }
  }
  run.report = json::parse(read_text(report));
  return run;
}

class BadInput : public testing::TestWithParam<json> {};
class DISABLED_BadInputKnownBug : public testing::TestWithParam<json> {};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DISABLED_BadInputKnownBug);  // none known now

void run_case(const json& c) {
  const Paths p = paths_of(c);
  const bool cli_only = c.value("cli_only", false);
  const std::string expect = c["expect"];
  SCOPED_TRACE(c["id"].get<std::string>() + ": " + c["title"].get<std::string>());

  // the library
  if (!cli_only) {
    const LibraryRun lib = run_library(p);
    if (expect == "error") {
      EXPECT_EQ(lib.error, expected_message(c, p)) << "library";
    } else {
      ASSERT_EQ(lib.error, "") << "library";
      EXPECT_EQ(check_uvs(lib.mesh, corners_of(lib.mesh, lib.result), seam_set(lib.seams), c.value("isometric", false)),
                "")
          << "library";
      EXPECT_EQ(static_cast<int>(lib.result.islands.size()), c["islands"].get<int>()) << "library";
      EXPECT_TRUE(lib.result.uv.allFinite());
    }
  }

  // the CLI
  const std::string tag = case_name(testing::TestParamInfo<json>(c, 0));
  const CliRun cli = run_cli(p, tag);
  if (expect == "error") {
    EXPECT_EQ(cli.status, 2) << cli.err;
    EXPECT_EQ(cli.err, "cuv: error: " + expected_message(c, p) + "\n");
    EXPECT_FALSE(cli.wrote_output);
  } else {
    ASSERT_EQ(cli.status, 0) << cli.err;
    const cuv::PolygonMesh mesh = cuv::read_mesh(p.mesh);
    const cuv::CaseFile file = p.case_file.empty() ? cuv::CaseFile{} : cuv::read_case_file(p.case_file);
    EXPECT_EQ(check_uvs(mesh, cli.corners, seam_set(file.seams), c.value("isometric", false)), "") << "CLI";
    EXPECT_EQ(cli.report["islands"].size(), c["islands"].get<size_t>()) << "CLI";
    EXPECT_EQ(cli.report["flipped_faces"], json::array()) << "CLI";
  }
}

TEST_P(BadInput, LibraryAndCliAgreeWithTheCatalogue) { run_case(GetParam()); }
TEST_P(DISABLED_BadInputKnownBug, LibraryAndCliAgreeWithTheCatalogue) { run_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, testing::ValuesIn(cases(false)), case_name);
INSTANTIATE_TEST_SUITE_P(DISABLED_Catalogue, DISABLED_BadInputKnownBug, testing::ValuesIn(cases(true)), case_name);

TEST(BadInputCatalogue, CoversTheIssue) {
  // every catalogue id of reliability.md that applies to the library, and the brief's list
  std::set<std::string> ids;
  for (const json& c : load_catalogue()) ids.insert(c["id"].get<std::string>().substr(0, 5));
  for (const char* id : {"BI-01", "BI-02", "BI-03", "BI-04", "BI-05", "BI-06", "BI-07", "BI-08", "BI-09", "BI-10",
                         "BI-12", "BI-13", "BI-14", "BI-15", "BI-16", "BI-17", "BI-18", "BC-01", "BC-02", "BC-03",
                         "BC-04"})
    EXPECT_TRUE(ids.count(id)) << id;
}

}  // namespace
