// Mesh, case and report files, and the polygon triangulation behind the CLI.

#include "cuv/errors.h"
#include "cuv/io/constraint_file.h"
#include "cuv/io/mesh_file.h"
#include "cuv/io/report_file.h"
#include "cuv/triangulate.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace {

namespace fs = std::filesystem;

std::string tmp_path(const std::string& name) { return cuv_test::scratch_path("io", name); }

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = tmp_path(name);
  cuv_test::write_text_file(path, text);
  return path;
}

using cuv_test::input_error;

// Four faces on 7 vertices in an order OpenMesh's builder would not keep:
// a quad, a triangle, a third face on edge (1, 4) and a duplicate of face 1.
const std::vector<std::vector<int>> kFaces = {{0, 1, 4, 3}, {1, 2, 4}, {1, 4, 5}, {1, 2, 4}, {4, 6, 5}};
const std::vector<std::array<double, 3>> kPoints = {
    {0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}, {0.1, 0.1, 0.3}, {1.0 / 3, 0.7, 0.3}};

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string obj_text() {
  std::ostringstream s;
  s << "# test mesh\n";
  for (const auto& p : kPoints) s << "v " << fmt(p[0]) << " " << fmt(p[1]) << " " << fmt(p[2]) << "\n";
  for (const auto& f : kFaces) {
    s << "f";
    for (int v : f) s << " " << v + 1;
    s << "\n";
  }
  return s.str();
}

std::string off_text() {
  std::ostringstream s;
  s << "OFF\n" << kPoints.size() << " " << kFaces.size() << " 0\n";
  for (const auto& p : kPoints) s << fmt(p[0]) << " " << fmt(p[1]) << " " << fmt(p[2]) << "\n";
  for (const auto& f : kFaces) {
    s << f.size();
    for (int v : f) s << " " << v;
    s << "\n";
  }
  return s.str();
}

std::string ply_text() {
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\nelement vertex " << kPoints.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << kFaces.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : kPoints) s << fmt(p[0]) << " " << fmt(p[1]) << " " << fmt(p[2]) << "\n";
  for (const auto& f : kFaces) {
    s << f.size();
    for (int v : f) s << " " << v;
    s << "\n";
  }
  return s.str();
}

void expect_test_mesh(const cuv::PolygonMesh& mesh, double position_tolerance) {
  ASSERT_EQ(mesh.vertices.rows(), static_cast<Eigen::Index>(kPoints.size()));
  for (size_t i = 0; i < kPoints.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(mesh.vertices(static_cast<Eigen::Index>(i), k), kPoints[i][k], position_tolerance)
          << "vertex " << i;
    }
  }
  EXPECT_EQ(mesh.faces, kFaces);
}

TEST(IoMesh, ObjKeepsVertexAndFaceOrderInDoublePrecision) {
  const cuv::PolygonMesh mesh = cuv::read_mesh(write_text("order.obj", obj_text()));
  expect_test_mesh(mesh, 0.0);  // OBJ `v` lines are re-read as doubles: exact
}

TEST(IoMesh, OffKeepsVertexAndFaceOrder) {
  // Our own OFF / PLY readers parse doubles (OpenMesh's parse floats): exact.
  expect_test_mesh(cuv::read_mesh(write_text("order.off", off_text())), 0.0);
}

TEST(IoMesh, PlyKeepsVertexAndFaceOrder) {
  expect_test_mesh(cuv::read_mesh(write_text("order.PLY", ply_text())), 0.0);
}

TEST(IoMesh, ObjWithTexturesAndNormalsKeepsOnlyPositionIndices) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\n"
      "f 1/1/1 2/2/1 3/1/1 4/2/1 # a comment\nf -4//1 -2//1 -1//1\n";
  const cuv::PolygonMesh mesh = cuv::read_mesh(write_text("attributes.obj", text));
  const std::vector<std::vector<int>> faces = {{0, 1, 2, 3}, {0, 2, 3}};
  EXPECT_EQ(mesh.faces, faces);
}

TEST(IoMesh, ErrorsNameTheFile) {
  const std::string missing = tmp_path("does_not_exist.obj");
  EXPECT_NE(input_error([&] { cuv::read_mesh(missing); }).find(missing + ": cannot open"),
            std::string::npos);

  const std::string stl = write_text("mesh.stl", "solid x\nendsolid x\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(stl); }).find("unknown mesh format \".stl\""),
            std::string::npos);

  const std::string garbage = write_text("garbage.obj", "this is not a mesh\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(garbage); }), garbage + ": the file has no faces");

  const std::string bad_off = write_text("bad.off", "NOT AN OFF FILE\n1 2 3\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(bad_off); }).find(bad_off + ": not a readable"),
            std::string::npos);
}

TEST(IoMesh, FaceIndexOutOfRangeIsAnInputError) {
  const std::string obj = write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 9\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(obj); }),
            obj + ": face 1 refers to vertex 8, but the file has 3 vertices (indices are 0-based)");
  const std::string off = write_text("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(off); }).find("face 0 refers to vertex 3"),
            std::string::npos);
}

TEST(IoMesh, ObjFacesOpenMeshWouldDropAreReportedNotSkipped) {
  const std::string two = write_text("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(two); }), two + ": face 1 (line 5) has 2 vertices");
  const std::string repeat =
      write_text("repeat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 2 3\nf 1 2 3\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(repeat); }).find("face 0 (line 5) repeats a vertex"),
            std::string::npos);
}

// ---------------------------------------------------------------------------

// An L-shaped hexagon (area 3), concave at corner 3, placed in a tilted plane.
cuv::PolygonMesh l_hexagon(bool clockwise) {
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  cuv::PolygonMesh mesh;
  mesh.vertices.resize(6, 3);
  for (int i = 0; i < 6; ++i) {
    mesh.vertices.row(i) = (rotation * Eigen::Vector3d(outline[i].x(), outline[i].y(), 0)).transpose();
  }
  mesh.faces = {clockwise ? std::vector<int>{0, 5, 4, 3, 2, 1} : std::vector<int>{0, 1, 2, 3, 4, 5}};
  return mesh;
}

void expect_valid_triangulation_of_l(bool clockwise) {
  const cuv::PolygonMesh mesh = l_hexagon(clockwise);
  const cuv::Triangulation tri = cuv::triangulate(mesh);
  ASSERT_EQ(tri.triangles.rows(), 4);
  // The polygon's plane normal, oriented by its vertex order.
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d normal = rotation * Eigen::Vector3d(0, 0, clockwise ? -1 : 1);
  double area = 0;
  for (int t = 0; t < 4; ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(tri.triangles(t, 0));
    const Eigen::Vector3d b = mesh.vertices.row(tri.triangles(t, 1));
    const Eigen::Vector3d c = mesh.vertices.row(tri.triangles(t, 2));
    const double signed_area = 0.5 * (b - a).cross(c - a).dot(normal);
    EXPECT_GT(signed_area, 1e-9) << "triangle " << t;
    area += signed_area;
    EXPECT_EQ(tri.face_of_triangle[t], 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(mesh.faces[0][tri.corner_of_triangle[t][k]], tri.triangles(t, k));
    }
  }
  // Positive triangles summing to the polygon's area cannot overlap: they cover it.
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(IoTriangulate, ConcaveLShapedHexagonGetsPositiveTrianglesCoveringIt) {
  expect_valid_triangulation_of_l(false);
  expect_valid_triangulation_of_l(true);
}

TEST(IoTriangulate, TrianglesKeepTheirIndicesAndCornersMapBack) {
  cuv::PolygonMesh mesh;
  mesh.vertices = cuv::MatX3d::Random(6, 3);
  mesh.faces = {{0, 1, 2}, {2, 1, 3, 4}, {4, 3, 5}};
  const cuv::Triangulation tri = cuv::triangulate(mesh);
  ASSERT_EQ(tri.triangles.rows(), 4);
  EXPECT_EQ(tri.face_of_triangle, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(tri.triangles.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(tri.triangles.row(3), Eigen::RowVector3i(4, 3, 5));
  EXPECT_EQ(tri.corner_of_triangle[3], (std::array<int, 3>{7, 8, 9}));

  EXPECT_EQ(cuv::triangles_of_faces(tri, {2, 1}), (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(input_error([&] { cuv::triangles_of_faces(tri, {3}); }),
            "face 3 is out of range 0..2");

  // Corner UVs: write the corner index into each triangle corner's UV, map back.
  cuv::CornerUV uv(12, 2);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) uv.row(3 * t + k) << tri.corner_of_triangle[t][k], -1.0;
  const cuv::MatX2d corner_uv = cuv::polygon_corner_uv(tri, uv, cuv::corner_count(mesh));
  ASSERT_EQ(corner_uv.rows(), 10);
  for (int c = 0; c < 10; ++c) EXPECT_EQ(corner_uv(c, 0), c);
}

TEST(IoTriangulate, FaceWithTwoVerticesIsAnInputError) {
  cuv::PolygonMesh mesh;
  mesh.vertices = cuv::MatX3d::Random(3, 3);
  mesh.faces = {{0, 1, 2}, {0, 1}};
  EXPECT_EQ(input_error([&] { cuv::triangulate(mesh); }), "face 1 has 2 vertices");
}

TEST(IoTriangulate, DegeneratePolygonStillGetsAFan) {
  cuv::PolygonMesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0;  // all on one line
  mesh.faces = {{0, 1, 2, 3}};
  EXPECT_EQ(cuv::triangulate(mesh).triangles.rows(), 2);
}

// ---------------------------------------------------------------------------

// The `vt` rows and the `f` lines' (v, vt) pairs of an OBJ, 0-based.
TEST(IoObjWriter, ReReadGivesTheSameFacesAndCornerUvs) {
  const cuv::PolygonMesh mesh = cuv::read_mesh(write_text("source.obj", obj_text()));
  const int corners = cuv::corner_count(mesh);
  cuv::MatX2d uv(corners, 2);
  for (int c = 0; c < corners; ++c) uv.row(c) << 0.1 * c, 1.0 / (c + 3);
  const std::string out = tmp_path("written.obj");
  cuv::write_obj(out, mesh, uv);

  const cuv::PolygonMesh again = cuv::read_mesh(out);
  EXPECT_EQ(again.faces, mesh.faces);
  EXPECT_EQ(again.vertices, mesh.vertices);  // the shortest form round-trips doubles exactly
  const cuv_test::ObjFile written = cuv_test::read_obj(out);
  ASSERT_EQ(static_cast<int>(written.vt.size()), corners);
  int c = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    ASSERT_EQ(written.faces[f].size(), mesh.faces[f].size());
    for (size_t k = 0; k < mesh.faces[f].size(); ++k, ++c) {
      EXPECT_EQ(written.faces[f][k].first, mesh.faces[f][k]);
      EXPECT_EQ(written.faces[f][k].second, c);  // one vt per corner, in corner order
      EXPECT_EQ(written.vt[c], Eigen::Vector2d(uv(c, 0), uv(c, 1)));
    }
  }
  // Nothing but the result is left in the directory (no temporary file).
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(IoObjWriter, FailureLeavesNoFile) {
  const cuv::PolygonMesh mesh = cuv::read_mesh(write_text("source2.obj", obj_text()));
  const std::string out = tmp_path("no_such_dir/out.obj");
  const cuv::MatX2d uv = cuv::MatX2d::Zero(cuv::corner_count(mesh), 2);
  EXPECT_NE(input_error([&] { cuv::write_obj(out, mesh, uv); }).find(out + ": cannot write"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  const std::string wrong = tmp_path("wrong_size.obj");
  EXPECT_NE(input_error([&] { cuv::write_obj(wrong, mesh, cuv::MatX2d::Zero(2, 2)); }), "");
  EXPECT_FALSE(fs::exists(wrong));
}

// ---------------------------------------------------------------------------

std::string case_error(const std::string& name, const std::string& text) {
  const std::string path = write_text(name, text);
  return input_error([&] { cuv::read_case_file(path); });
}

TEST(IoCaseFile, ReadsSeamsConstraintsAndOptions) {
  const std::string path = write_text(
      "good.json",
      R"({"seams": [[12, 13], [13, 40]],
          "constraints": [{"type": "line", "vertices": [5, 6, 9]}, {"type": "pin", "vertex": 7, "uv": [0.25, 0.5]}],
          "options": {"max_iterations": 7, "flip_weight_increment": 2.5, "threads": 1,
                      "untangle_iterations": 0}})");
  const cuv::CaseFile c = cuv::read_case_file(path);
  ASSERT_EQ(c.seams.rows(), 2);
  EXPECT_EQ(c.seams.row(1), Eigen::RowVector2i(13, 40));
  ASSERT_TRUE(c.constraints.is_array());
  EXPECT_EQ(c.constraints.size(), 2u);
  EXPECT_EQ(c.constraints[1]["type"], "pin");
  EXPECT_EQ(c.options.max_iterations, 7);
  EXPECT_EQ(c.options.flip_weight_increment, 2.5);
  EXPECT_EQ(c.options.threads, 1);
  EXPECT_EQ(c.options.untangle_iterations, 0);

  const cuv::CaseFile empty = cuv::read_case_file(write_text("empty.json", "{}"));
  EXPECT_EQ(empty.seams.rows(), 0);
  EXPECT_TRUE(empty.constraints.is_array() && empty.constraints.empty());
  EXPECT_EQ(empty.options.max_iterations, cuv::Options{}.max_iterations);
}

TEST(IoCaseFile, NotJsonGivesTheParsePosition) {
  const std::string message = case_error("broken.json", "{\"seams\": [[1, 2],\n  oops]}");
  EXPECT_NE(message.find("constraint file "), std::string::npos) << message;
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("line 2, column 3"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(IoCaseFile, ErrorsNameTheJsonPath) {
  const std::string path = tmp_path("x.json");
  auto ends_with = [](const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  struct Case {
    const char* json;
    const char* tail;
  };
  const Case cases[] = {
      {R"({"seam": []})", R"(unknown key "seam" (expected seams, constraints, options))"},
      {R"({"options": {"iterations": 3}})", R"(unknown key "options.iterations" (expected max_iterations, reweighting, flip_weight_increment, threads, refine, minimize_distortion, refine_iterations, untangle_iterations, memory_limit_mb))"},
      {R"({"options": {"max_iterations": "40"}})", R"("options.max_iterations" must be a non-negative integer)"},
      {R"({"options": {"max_iterations": -1}})", R"("options.max_iterations" must be a non-negative integer)"},
      {R"({"options": {"max_iterations": 4.5}})", R"("options.max_iterations" must be a non-negative integer)"},
      {R"({"options": {"threads": true}})", R"("options.threads" must be a non-negative integer)"},
      {R"({"options": {"untangle_iterations": -5}})", R"("options.untangle_iterations" must be a non-negative integer)"},
      {R"({"options": {"flip_weight_increment": 0}})", R"("options.flip_weight_increment" must be a positive number)"},
      {R"({"options": []})", R"("options" must be an object)"},
      {R"({"seams": [[1, 2], [3]]})", R"("seams[1]" must be a pair of integer vertex indices [a, b])"},
      {R"({"seams": [[1, 2], [3, 4.5]]})", R"("seams[1]" must be a pair of integer vertex indices [a, b])"},
      {R"({"seams": {"a": 1}})", R"("seams" must be an array of [a, b] vertex pairs)"},
      {R"({"constraints": {"type": "line"}})", R"("constraints" must be an array)"},
      {R"([1, 2])", R"(the top level must be an object with "seams", "constraints", "options")"},
  };
  for (const Case& c : cases) {
    std::ofstream(path) << c.json;
    const std::string message = input_error([&] { cuv::read_case_file(path); });
    EXPECT_TRUE(ends_with(message, std::string("constraint file ") + path + ": " + c.tail))
        << c.json << "\n  gave: " << message;
  }
}

TEST(IoCaseFile, MissingFileIsAnInputError) {
  const std::string path = tmp_path("missing.json");
  EXPECT_NE(input_error([&] { cuv::read_case_file(path); }).find("cannot open"), std::string::npos);
}

// ---------------------------------------------------------------------------

TEST(IoReport, UsesInputFacesAndTheModuleKeys) {
  cuv::PolygonMesh mesh;
  mesh.vertices = cuv::MatX3d::Random(6, 3);
  mesh.faces = {{0, 1, 2}, {2, 1, 3, 4}, {4, 3, 5}};
  const cuv::Triangulation tri = cuv::triangulate(mesh);  // triangles 1 and 2 are face 1
  cuv::Result result;
  result.uv = cuv::CornerUV::Zero(12, 2);
  result.island_of_face = {0, 0, 0, 1};
  result.islands = {{3, 1, 4, 2}, {1, 1, 0, 0}};
  result.flipped_faces = {2, 1};
  result.iterations = 4;
  result.distortion = {1.5, 0.25};
  result.timings = {{"step1", 0.5}};
  result.constraints = {{"line", 1e-9, true}};
  const nlohmann::json report = cuv::report_json(result, tri, 3, 6);

  std::vector<std::string> keys;
  for (const auto& item : report.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"constraints", "distortion", "faces", "flipped_faces",
                                            "islands", "iterations", "timings", "triangles",
                                            "vertices"}));
  EXPECT_EQ(report["flipped_faces"], nlohmann::json::array({1}));
  EXPECT_EQ(report["islands"][0],
            (nlohmann::json{{"faces", 2}, {"boundary_loops", 1}, {"iterations", 4}, {"flipped", 1},
                            {"stage", "reweighting"}, {"refine_iterations", 0}, {"energy_before", 0.0},
                            {"energy_after", 0.0}}));
  EXPECT_EQ(report["islands"][1]["faces"], 1);
  EXPECT_EQ(report["iterations"], 4);
  EXPECT_EQ(report["constraints"],
            nlohmann::json::parse(R"([{"type": "line", "residual": 1e-9, "satisfied": true}])"));
  EXPECT_EQ(report["distortion"]["conformal"], 1.5);
  EXPECT_EQ(report["timings"]["step1"], 0.5);
  EXPECT_EQ(report["faces"], 3);
  EXPECT_EQ(report["triangles"], 4);
  EXPECT_EQ(report["vertices"], 6);

  const std::string path = tmp_path("report.json");
  cuv::write_report(path, report);
  std::ifstream in(path);
  EXPECT_EQ(nlohmann::json::parse(in), report);
}

}  // namespace

namespace cuv_test {
namespace {

// CGAL's tools write comment lines before the OFF header.
TEST(IoRead, OffWithCommentsBeforeTheHeader) {
  const std::string path = write_text(
      "commented.off", "# Output of a CGAL tool\n#CBP\n\nOFF\n# counts\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const cuv::PolygonMesh mesh = cuv::read_mesh(path);
  ASSERT_EQ(mesh.vertices.rows(), 3);
  ASSERT_EQ(mesh.faces.size(), 1u);
  EXPECT_EQ(mesh.faces[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(mesh.vertices(1, 0), 1.0);
}

// Numbers std::from_chars leaves to strtod (a leading '+', hex, a value past
// the double range) read as strtod reads them; the others as the nearest
// double, as strtod would.
TEST(IoRead, NumbersInEveryFormStrtodReads) {
  const std::string path = write_text(
      "forms.off", "OFF\n+3 1 0\n+0.5 0x1p-1 -2.5e-3\n1e400 -1e400 4.9e-324\n0.1 1e-5 -0\n+3 0 1 2\n");
  const cuv::PolygonMesh mesh = cuv::read_mesh(path);
  ASSERT_EQ(mesh.vertices.rows(), 3);
  EXPECT_EQ(mesh.vertices(0, 0), 0.5);
  EXPECT_EQ(mesh.vertices(0, 1), 0.5);
  EXPECT_EQ(mesh.vertices(0, 2), -2.5e-3);
  EXPECT_EQ(mesh.vertices(1, 0), std::numeric_limits<double>::infinity());  // (validation names it)
  EXPECT_EQ(mesh.vertices(1, 1), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(mesh.vertices(1, 2), std::strtod("4.9e-324", nullptr));  // the least subnormal
  EXPECT_EQ(mesh.vertices(2, 0), 0.1);
  EXPECT_EQ(mesh.vertices(2, 1), 1e-5);
  EXPECT_TRUE(std::signbit(mesh.vertices(2, 2)));
  ASSERT_EQ(mesh.faces.size(), 1u);
  EXPECT_EQ(mesh.faces[0], (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace cuv_test
