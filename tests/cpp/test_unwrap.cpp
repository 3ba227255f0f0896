// End to end through cuv::unwrap: shapes with a known flattening.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

TEST(Unwrap, PlanarMeshComesBackIsometric) {
  const cuv::MeshInput in = irregular_planar_grid(12, 7);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(rigid_fit_error(in, r), 1e-9);
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Unwrap, PlanarMeshAtAnyScaleAndPosition) {
  for (double scale : {1e-9, 1e-3, 1e3, 1e9}) {
    cuv::MeshInput in = irregular_planar_grid(8, 3);
    in.vertices = (in.vertices * scale).rowwise() + Eigen::RowVector3d(1e3, -2e3, 5e2) * scale;
    const cuv::Result r = cuv::unwrap(in);
    EXPECT_LT(max_edge_length_error(in, r), 1e-9) << "scale " << scale;
    EXPECT_EQ(count_flipped(r), 0) << "scale " << scale;
  }
}

TEST(Unwrap, RolledCylinderPatchIsDevelopedIsometrically) {
  const cuv::MeshInput in = cylinder_patch(16, 0.4, 4.0);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Unwrap, ConePatchIsDevelopedIsometrically) {
  const cuv::MeshInput in = cone_patch(16, 0.5, 2.5);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Unwrap, PlanarAnnulusKeepsItsHoleRound) {
  const cuv::MeshInput in = planar_annulus(4, 32);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
  ASSERT_EQ(r.islands.size(), 1u);
  EXPECT_EQ(r.islands[0].boundary_loops, 2);
}

TEST(Unwrap, TubeCutBySeamIsContinuousElsewhereAndIsometric) {
  const cuv::MeshInput in = open_tube_with_seam(6, 24);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_EQ(r.islands.size(), 1u);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
  EXPECT_GT(max_corner_gap(in, r, true), 1.0);  // the seam opens by the circumference
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Unwrap, CurvedSurfacesAreFlipFreeAndFinite) {
  const cuv::MeshInput bump = grid(20, [](double x, double y) {
    return 0.5 * std::exp(-((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) / 0.02);
  });
  for (const cuv::MeshInput& in : {bump, spherical_band(6, 40)}) {
    const cuv::Result r = cuv::unwrap(in);
    EXPECT_TRUE(r.uv.allFinite());
    EXPECT_EQ(count_flipped(r), 0);
    EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
  }
}

// One island with two threads: step 2's matrix is factorised on the second
// while step 1 runs (solve_island.cpp), and the flips are repaired cluster
// by cluster on both. The same UVs as on one thread, up to the BLAS's
// rounding (step 1 then runs on one BLAS thread).
TEST(Unwrap, TwoThreadsOnOneIslandGiveTheSameUVs) {
  const cuv::MeshInput in = sphere_with_hole(16, 32, 0.2);
  cuv::Options one, two;
  one.threads = 1;
  two.threads = 2;
  const cuv::Result a = cuv::unwrap(in, one), b = cuv::unwrap(in, two);
  ASSERT_EQ(a.uv.rows(), b.uv.rows());
  EXPECT_GT(a.iterations, 0);
  EXPECT_EQ(count_flipped(a), 0);
  EXPECT_EQ(count_flipped(b), 0);
  EXPECT_LT((a.uv - b.uv).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(max_corner_gap(in, b, false), 1e-12);
}

TEST(Unwrap, SeamsSplitIntoIslandsThatDoNotOverlap) {
  cuv::MeshInput in = grid(4);
  // cut the grid along its middle column x = 0.5 (vertices 2, 7, 12, 17, 22)
  in.seams.resize(4, 2);
  for (int r = 0; r < 4; ++r) in.seams.row(r) << 5 * r + 2, 5 * (r + 1) + 2;
  const cuv::Result r = cuv::unwrap(in);
  ASSERT_EQ(r.islands.size(), 2u);
  double max_u[2] = {-1e300, -1e300}, min_u[2] = {1e300, 1e300};
  for (int t = 0; t < in.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i = r.island_of_face[t];
      max_u[i] = std::max(max_u[i], r.uv(3 * t + k, 0));
      min_u[i] = std::min(min_u[i], r.uv(3 * t + k, 0));
    }
  EXPECT_TRUE(max_u[0] < min_u[1] || max_u[1] < min_u[0]);
  EXPECT_LT(max_edge_length_error(in, r), 1e-9);
}

}  // namespace
}  // namespace cuv_test
