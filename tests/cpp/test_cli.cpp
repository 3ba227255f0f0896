// The `cuv` executable as a user runs it: exit codes, a line per error, and
// the OBJ it writes (same faces in order, one vt per corner, isometric UVs
// for a planar mesh).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using cuv_test::CommandRun;
using cuv_test::read_text;

std::string tmp_path(const std::string& name) { return cuv_test::scratch_path("cli", name); }

CommandRun run_cli(const std::string& args) { return cuv_test::run_cuv(args, "cli"); }

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A planar quad grid with uneven spacing, rotated into a general plane.
struct Grid {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> faces;
};

Grid planar_quad_grid(int nx, int ny) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 2).normalized()).toRotationMatrix();
  Grid grid;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = 0.1 * i + 0.013 * i * i, y = 0.07 * j + 0.01 * std::sin(1.0 * i);
      grid.points.push_back(rotation * Eigen::Vector3d(x, y, 0) + Eigen::Vector3d(1, 2, 3));
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      grid.faces.push_back({a, a + 1, a + nx + 2, a + nx + 1});
    }
  }
  return grid;
}

std::string write_obj(const std::string& name, const Grid& grid) {
  const std::string path = tmp_path(name);
  std::ofstream out(path);
  for (const auto& p : grid.points) out << "v " << fmt(p.x()) << " " << fmt(p.y()) << " " << fmt(p.z()) << "\n";
  for (const auto& f : grid.faces) {
    out << "f";
    for (int v : f) out << " " << v + 1;
    out << "\n";
  }
  return path;
}

using Obj = cuv_test::ObjFile;

// The OBJ the CLI wrote; every corner must have its vt.
Obj parse_obj(const std::string& path) {
  Obj obj = cuv_test::read_obj(path);
  for (const auto& face : obj.faces)
    for (const auto& corner : face) EXPECT_GE(corner.second, 0) << "a corner without vt in " << path;
  return obj;
}

void expect_one_error_line(const CommandRun& run) {
  EXPECT_EQ(run.err.rfind("cuv: error: ", 0), 0u) << run.err;
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "more than one line: " << run.err;
}

TEST(CliUnwrap, PlanarQuadGridIsFlattenedIsometricallyWithFacesInOrder) {
  const Grid grid = planar_quad_grid(5, 4);
  const std::string in = write_obj("grid.obj", grid), out = tmp_path("grid_out.obj");
  const std::string report = tmp_path("grid_report.json");
  fs::remove(out);
  const CommandRun run = run_cli("unwrap '" + in + "' -o '" + out + "' --report '" + report + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "");

  const Obj obj = parse_obj(out);
  ASSERT_EQ(obj.v.size(), grid.points.size());
  for (size_t i = 0; i < grid.points.size(); ++i) EXPECT_EQ(obj.v[i], grid.points[i]) << "v " << i;
  ASSERT_EQ(obj.faces.size(), grid.faces.size());
  ASSERT_EQ(obj.vt.size(), 4 * grid.faces.size());
  int corner = 0;
  double scale = 0;
  double worst = 0;
  for (size_t f = 0; f < grid.faces.size(); ++f) {
    ASSERT_EQ(obj.faces[f].size(), grid.faces[f].size());
    for (size_t k = 0; k < 4; ++k, ++corner) {
      EXPECT_EQ(obj.faces[f][k].first, grid.faces[f][k]);
      EXPECT_EQ(obj.faces[f][k].second, corner);  // one vt per corner, in order
    }
    // Every polygon edge (and a diagonal): UV length / 3D length is one
    // common scale (the solver fixes it to 1; the contract is "up to scale").
    for (size_t k = 0; k < 4; ++k) {
      for (size_t l = k + 1; l < 4; ++l) {
        const auto [vi, ti] = obj.faces[f][k];
        const auto [vj, tj] = obj.faces[f][l];
        const double ratio = (obj.vt[tj] - obj.vt[ti]).norm() / (grid.points[vj] - grid.points[vi]).norm();
        if (scale == 0) scale = ratio;
        worst = std::max(worst, std::abs(ratio / scale - 1));
      }
    }
  }
  EXPECT_LT(worst, 1e-9);

  const nlohmann::json r = nlohmann::json::parse(read_text(report));
  EXPECT_EQ(r["faces"], 20);
  EXPECT_EQ(r["triangles"], 40);
  EXPECT_EQ(r["vertices"], 30);
  EXPECT_EQ(r["flipped_faces"], nlohmann::json::array());
  EXPECT_EQ(r["constraints"], nlohmann::json::array());
  EXPECT_TRUE(r["timings"].contains("write"));
  ASSERT_EQ(r["islands"].size(), 1u);
  EXPECT_EQ(r["islands"][0]["faces"], 20);
  for (const char* key : {"iterations", "distortion"}) EXPECT_TRUE(r.contains(key)) << key;
}

TEST(CliUnwrap, RemainingFlipsAreAWarningNotAnError) {
  // A sphere with a tiny hole, no re-weighting: flips are expected, and
  // whatever remains must be a warning plus the report's list, with exit 0.
  Grid sphere;
  const int rings = 30, sectors = 30;
  for (int i = 0; i <= rings; ++i) {
    const double theta = 0.05 + (M_PI - 0.06) * i / rings;
    for (int j = 0; j < sectors; ++j) {
      const double phi = 2 * M_PI * j / sectors;
      sphere.points.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                 std::cos(theta));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const int a = i * sectors + j, b = i * sectors + (j + 1) % sectors;
      sphere.faces.push_back({a, a + sectors, b + sectors, b});
    }
  }
  const std::string in = write_obj("sphere.obj", sphere), out = tmp_path("sphere_out.obj");
  const std::string json = tmp_path("no_reweighting.json"), report = tmp_path("sphere_report.json");
  std::ofstream(json) << R"({"options": {"max_iterations": 0}})";
  const CommandRun run =
      run_cli("unwrap '" + in + "' --constraints '" + json + "' -o '" + out + "' --report '" + report + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(out));
  const nlohmann::json r = nlohmann::json::parse(read_text(report));
  const auto& flipped = r["flipped_faces"];
  if (flipped.empty()) {
    EXPECT_EQ(run.err, "");
  } else {
    EXPECT_EQ(run.err.rfind("cuv: warning: " + std::to_string(flipped.size()) + " of " +
                                std::to_string(sphere.faces.size()) + " faces still flipped", 0),
              0u)
        << run.err;
  }
  for (size_t i = 0; i < flipped.size(); ++i) {  // input faces, sorted, unique
    EXPECT_LT(flipped[i].get<int>(), static_cast<int>(sphere.faces.size()));
    if (i) EXPECT_LT(flipped[i - 1].get<int>(), flipped[i].get<int>());
  }
}

TEST(CliUnwrap, HelpExitsZero) {
  const CommandRun run = run_cli("--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("usage: cuv unwrap"), std::string::npos);
}

// Each bad input: exit 2, one "cuv: error:" line, and no output file.
void expect_bad_input(const std::string& args_before_output, const std::string& needle) {
  const std::string out = tmp_path("bad_out.obj");
  fs::remove(out);
  const CommandRun run = run_cli(args_before_output + " -o '" + out + "'");
  EXPECT_EQ(run.status, 2) << run.err;
  expect_one_error_line(run);
  EXPECT_NE(run.err.find(needle), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(CliErrors, MissingInputFile) {
  expect_bad_input("unwrap '" + tmp_path("nope.obj") + "'", "nope.obj: cannot open file");
}

TEST(CliErrors, BadJsonConstraintFile) {
  const std::string in = write_obj("small.obj", planar_quad_grid(2, 2));
  const std::string json = tmp_path("bad.json");
  std::ofstream(json) << "{\"seams\": [[0, 1]";
  expect_bad_input("unwrap '" + in + "' --constraints '" + json + "'", "not valid JSON");
}

TEST(CliErrors, UnknownOptionKey) {
  const std::string in = write_obj("small2.obj", planar_quad_grid(2, 2));
  const std::string json = tmp_path("unknown.json");
  std::ofstream(json) << R"({"options": {"max_iter": 3}})";
  expect_bad_input("unwrap '" + in + "' --constraints '" + json + "'", "\"options.max_iter\"");
}

TEST(CliErrors, FaceIndexOutOfRange) {
  const std::string in = tmp_path("range.obj");
  std::ofstream(in) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 3 17\n";
  expect_bad_input("unwrap '" + in + "'", "face 1 refers to vertex 16");
}

TEST(CliErrors, SolverInputErrorsNameTheInputFace) {
  // A third quad on edge (1, 4): the solver rejects the non-manifold edge and
  // its triangle numbers are translated back to the quads.
  const std::string in = tmp_path("nonmanifold.obj");
  std::ofstream(in) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 1 0 1\nv 1 1 1\n"
                       "f 1 2 5 4\nf 2 3 6 5\nf 2 7 8 5\n";
  expect_bad_input("unwrap '" + in + "'", "(triangle ");
}

TEST(CliErrors, EveryFaultTheSolveFoundHasItsLine) {
  // two "circles" along the rows of a 4 x 3 grid: no edge closes either
  const std::string in = write_obj("two_faults.obj", planar_quad_grid(4, 3));
  const std::string json = tmp_path("two_faults.json");
  std::ofstream(json) << R"({"constraints": [{"type": "circle", "vertices": [0, 1, 2]},
                                             {"type": "circle", "vertices": [10, 11, 12]}]})";
  const std::string out = tmp_path("two_faults_out.obj");
  fs::remove(out);
  const CommandRun run = run_cli("unwrap '" + in + "' --constraints '" + json + "' -o '" + out + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err.rfind("cuv: error: constraint 0 (circle): vertices ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("\ncuv: error: constraint 1 (circle): vertices "), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 2) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliErrors, UsageErrors) {
  const std::string in = write_obj("small3.obj", planar_quad_grid(2, 2));
  expect_bad_input("unwrap '" + in + "' --frobnicate", "unknown option --frobnicate");
  expect_bad_input("flatten '" + in + "'", "unknown command \"flatten\"");
  const CommandRun run = run_cli("unwrap '" + in + "'");  // no -o
  EXPECT_EQ(run.status, 2);
  expect_one_error_line(run);
}

}  // namespace
