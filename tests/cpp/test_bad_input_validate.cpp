// validate_input() on the inputs the catalogue cannot spell out in a file:
// long lists of offenders, orientation across seams, the range limits.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "cuv/errors.h"
#include "cuv/unwrap.h"
#include "cuv/validate.h"
#include "geometry_checks.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace cuv_test {
namespace {

std::string error_of(const cuv::MeshInput& in) {
  return input_error([&] { cuv::validate_input(in); });
}

TEST(ValidateBadInput, ListsNameTheFirstTenAndCountTheRest) {
  cuv::MeshInput in = grid(4);
  for (int v = 0; v < 14; ++v) in.vertices(v, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of(in), "14 vertices have non-finite coordinates: 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 and 4 more");
  in = grid(4);
  for (int f = 0; f < 12; ++f) in.triangles(f, 2) = -1 - f;
  EXPECT_EQ(error_of(in),
            "12 faces use vertices out of range (the mesh has 25 vertices): face 0 uses vertex -1, face 1 uses "
            "vertex -2, face 2 uses vertex -3, face 3 uses vertex -4, face 4 uses vertex -5, face 5 uses vertex -6, "
            "face 6 uses vertex -7, face 7 uses vertex -8, face 8 uses vertex -9, face 9 uses vertex -10 and 2 more");
}

TEST(ValidateBadInput, DuplicateFacesArePairedInFaceOrder) {
  cuv::MeshInput in = grid(2);  // 8 faces
  const Eigen::RowVector3i f1 = in.triangles.row(1), f6 = in.triangles.row(6);
  in.triangles.conservativeResize(11, 3);
  in.triangles.row(8) << f1(0), f1(2), f1(1);  // reversed
  in.triangles.row(9) << f1(1), f1(2), f1(0);  // rotated: three faces on one vertex set
  in.triangles.row(10) = f6;
  EXPECT_EQ(error_of(in),
            "3 pairs of faces use the same three vertices (duplicate faces): 1 and 8, 6 and 10, 8 and 9");
}

TEST(ValidateBadInput, FacesButNoVertices) {
  cuv::MeshInput in;
  in.triangles.resize(1, 3);
  in.triangles << 0, 1, 2;
  EXPECT_EQ(error_of(in), "face 0 uses vertex 0, but the mesh has no vertices");
}

TEST(ValidateBadInput, LooseVerticesAreNotChecked) {
  cuv::MeshInput in = grid(2);
  in.vertices.conservativeResize(10, 3);
  in.vertices.row(9) << std::numeric_limits<double>::infinity(), 0, 1e300;
  EXPECT_EQ(error_of(in), "");
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_TRUE(r.uv.allFinite());
}

TEST(ValidateBadInput, RangeLimits) {
  cuv::MeshInput in = grid(2);
  in.vertices *= 1e-120;
  EXPECT_EQ(error_of(in), "8 face(s) are smaller than 1e-100 (scale the mesh up): 0, 1, 2, 3, 4, 5, 6, 7");
  in = grid(2);
  in.vertices.row(3) *= 1e120;
  EXPECT_EQ(error_of(in), "vertex 3 has a coordinate larger than 1e+100 in magnitude; scale the mesh down");
  in = grid(2);
  in.vertices *= 1e-95;  // tiny but supported
  EXPECT_EQ(error_of(in), "");
  EXPECT_TRUE(cuv::unwrap(in).uv.allFinite());
}

TEST(ValidateBadInput, NeedlesPassZeroAreaFails) {
  cuv::MeshInput in = grid(1);  // (0,1,3), (0,3,2) on the unit square
  in.vertices.row(3) << 1e-13, 1e-13, 0;  // face 0 nearly collinear: relative height ~1e-13
  in.vertices.row(2) << 0, 1, 0;
  EXPECT_EQ(error_of(in), "");
  in.vertices.row(3) << 1e-15, 1e-15 * (1 + 1e-3), 0;
  EXPECT_NE(error_of(in).find("zero area"), std::string::npos) << error_of(in);
}

TEST(ValidateBadInput, OrientationMayDisagreeAcrossASeam) {
  // two triangles wound the same way on their shared edge: wrong if they are
  // glued there, fine when a seam cuts them apart
  cuv::MeshInput in = grid(1);
  std::swap(in.triangles(1, 1), in.triangles(1, 2));
  EXPECT_NE(error_of(in).find("oriented inconsistently"), std::string::npos);
  in.seams.resize(1, 2);
  in.seams << 0, 3;
  EXPECT_EQ(error_of(in), "");
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_EQ(r.islands.size(), 2u);
  EXPECT_TRUE(r.uv.allFinite());
}

TEST(ValidateBadInput, SeamOutOfRangeAndDegenerateSeam) {
  cuv::MeshInput in = grid(2);
  in.seams.resize(1, 2);
  in.seams << 0, 9;
  EXPECT_EQ(error_of(in), "seam 0 (0, 9) uses a vertex out of range");
  in.seams << 4, 4;
  EXPECT_EQ(error_of(in), "seam 0 (4, 4) is not an edge of the mesh");
}

TEST(ValidateBadInput, ManyNonManifoldEdgesAreAllCounted) {
  cuv::MeshInput in = grid(2);
  const int m = static_cast<int>(in.triangles.rows());
  in.vertices.conservativeResize(in.vertices.rows() + 2, 3);
  in.vertices.row(9) << 0.2, 0.2, 1;
  in.vertices.row(10) << 0.7, 0.7, 1;
  in.triangles.conservativeResize(m + 2, 3);
  in.triangles.row(m) << 0, 4, 9;       // a fin on the diagonal (0, 4)
  in.triangles.row(m + 1) << 4, 8, 10;  // and one on (4, 8)
  EXPECT_EQ(error_of(in),
            "non-manifold edge (0, 4) is shared by 3 faces: 0, 1, 8; 2 edges are shared by more than two faces: "
            "(0, 4), (4, 8)");
}

TEST(ValidateBadInput, TheSameInputGivesTheSameMessage) {
  cuv::MeshInput in = grid(6);
  for (int f = 1; f < in.triangles.rows(); f += 3) std::swap(in.triangles(f, 1), in.triangles(f, 2));
  const std::string first = error_of(in);
  EXPECT_FALSE(first.empty());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(error_of(in), first);
}

}  // namespace
}  // namespace cuv_test
