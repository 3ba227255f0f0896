// Inputs found by the fuzzers (tests/fuzz) and by the bad-input catalogue
// that expose bugs in files outside validation and IO. Each stays DISABLED_
// until its owner fixes it (run them with --gtest_also_run_disabled_tests);
// the fix is described next to each test.

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace cuv_test
