// Inputs found by the fuzzers (tests/fuzz) and by the bad-input catalogue
// that expose bugs in files outside validation and IO. Each stays DISABLED_
// until its owner fixes it (run them with --gtest_also_run_disabled_tests);
// the fix is described next to each test.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "cuv/errors.h"
#include "cuv/unwrap.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace cuv_test {
namespace {

std::string error_of(const cuv::MeshInput& in) { return unwrap_error(in); }

// fuzz_unwrap: a region constraint with no faces (possible through the C++
// API; the JSON reader already refuses it). lower_constraints.cpp,
// fix_region_edges() indexed islands_[-1] (UBSan: "addition of unsigned
// offset ... overflowed" in stl_vector.h). Fixed in check_indices().
TEST(BadInputRegression, EmptyRegionIsAnInputError) {
  cuv::MeshInput in = grid(4);
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Region;
  in.constraints = {c};
  EXPECT_EQ(error_of(in), "constraint 0 (region): a region needs at least one face");
}

// fuzz_unwrap: a shape of two vertices. lower_constraints.cpp plane_basis()
// and constraint_residuals.cpp plane_projection() took column 2 of the thin V
// of a 2 x 3 SVD (ASan: heap-buffer-overflow; silent garbage in Release).
// Fixed in both: ComputeFullV.
TEST(BadInputRegression, ShapeOfTwoVertices) {
  cuv::MeshInput in = grid(2);
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Shape;
  c.vertices = {3, 4};
  in.constraints = {c};
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_TRUE(r.uv.allFinite());
  EXPECT_LT(r.constraints.at(0).residual, 1e-9);
}

// catalogue BC-01e: the same vertex pinned twice to different places is
// a conflict named by both constraints, not the last pin silently winning.
TEST(BadInputRegression, OneVertexPinnedToTwoPlaces) {
  cuv::MeshInput in = grid(4);
  cuv::Constraint a, b;
  a.type = b.type = cuv::ConstraintType::Pin;
  a.vertex = b.vertex = 0;
  a.uv = Eigen::Vector2d(0, 0);
  b.uv = Eigen::Vector2d(1, 0);
  in.constraints = {a, b};
  EXPECT_EQ(error_of(in), "constraints 0, 1: vertex 0 is pinned to two different places");
}

// fuzz_files: a face 0.06 across in an island 1e12 across passed
// validation (its own corners, relative to its own size, are fine), but the
// island's coordinates, relative to its extent, put its corners on one
// line: zero area in step 1's frames and a NaN distortion in the result.
// Fixed in prepare_island(): check_island_areas() names the face. Here a
// fan in 19 hexagonal rings growing tenfold each (every face well shaped
// by itself), off-centre in its bounding box: the inner fan's faces are
// 1e-18 of the island, under double precision's resolution.
TEST(BadInputRegression, FaceTooSmallForItsIslandIsNamed) {
  cuv::MeshInput in;
  const int rings = 19, sides = 6;
  in.vertices.resize(1 + rings * sides, 3);
  in.vertices.row(0) << 0, 0, 0;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const double radius = std::pow(10.0, r), angle = 2 * M_PI * (k + 0.5 * r) / sides;
      in.vertices.row(1 + r * sides + k) << radius * std::cos(angle), radius * std::sin(angle), 0;
    }
  in.vertices.row(rings * sides) << 3e18, 0, 0;  // the outer ring pulled off-centre
  std::vector<std::array<int, 3>> faces;
  for (int k = 0; k < sides; ++k) faces.push_back({0, 1 + k, 1 + (k + 1) % sides});
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const int a = 1 + r * sides + k, b = 1 + r * sides + (k + 1) % sides;
      const int c = a + sides, d = b + sides;
      faces.push_back({a, c, d});
      faces.push_back({a, d, b});
    }
  in.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    in.triangles.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  const std::string error = error_of(in);
  EXPECT_NE(error.find("too small for their island"), std::string::npos) << error;
  EXPECT_NE(error.find(": 0, 1, 2"), std::string::npos) << error;  // the inner fan first
}

}  // namespace
}  // namespace cuv_test
