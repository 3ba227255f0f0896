// Each broken input gets an InputError whose text names the element.
#include <gtest/gtest.h>

#include <limits>

#include "cuv/errors.h"
#include "cuv/validate.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace cuv_test {
namespace {

std::string error_of(const cuv::MeshInput& in) {
  return input_error([&] { cuv::validate_input(in); });
}

TEST(Validate, GoodMeshPasses) { EXPECT_EQ(error_of(grid(3)), ""); }

TEST(Validate, NonFiniteCoordinate) {
  cuv::MeshInput in = grid(2);
  in.vertices(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of(in), "vertex 4 has a non-finite coordinate");
}

TEST(Validate, IndexOutOfRange) {
  cuv::MeshInput in = grid(2);
  in.triangles(3, 2) = 99;
  EXPECT_EQ(error_of(in), "face 3 uses vertex 99, out of range 0..8");
}

TEST(Validate, RepeatedVertex) {
  cuv::MeshInput in = grid(2);
  in.triangles(1, 2) = in.triangles(1, 0);
  EXPECT_EQ(error_of(in), "face 1 repeats vertex " + std::to_string(in.triangles(1, 0)));
}

TEST(Validate, ZeroArea) {
  cuv::MeshInput in = grid(2);  // face 0 is (0, 1, 4)
  in.vertices.row(1) = (in.vertices.row(0) + in.vertices.row(4)) / 2;
  EXPECT_EQ(error_of(in),
            "1 face(s) have zero area (collinear or coincident corners): 0; remove them or merge their vertices");
}

TEST(Validate, NonManifoldEdge) {
  cuv::MeshInput in = grid(1);  // triangles (0,1,3), (0,3,2)
  in.vertices.conservativeResize(5, 3);
  in.vertices.row(4) << 0.5, 0.5, 1;
  in.triangles.conservativeResize(3, 3);
  in.triangles.row(2) << 0, 3, 4;
  EXPECT_EQ(error_of(in), "non-manifold edge (0, 3) is shared by 3 faces: 0, 1, 2");
}

TEST(Validate, InconsistentOrientation) {
  cuv::MeshInput in = grid(1);
  std::swap(in.triangles(1, 1), in.triangles(1, 2));
  EXPECT_EQ(error_of(in),
            "faces 0 and 1 are oriented inconsistently across edge (0, 3); flip face 1 (recalculate normals)");
}

TEST(Validate, SeamThatIsNotAnEdge) {
  cuv::MeshInput in = grid(2);
  in.seams.resize(1, 2);
  in.seams << 0, 8;
  EXPECT_EQ(error_of(in), "seam 0 (0, 8) is not an edge of the mesh");
}

TEST(Validate, EmptyMesh) {
  cuv::MeshInput in;
  EXPECT_EQ(error_of(in), "the mesh has no faces");
}

}  // namespace
}  // namespace cuv_test
