// Figures from the UVs alone (metrics.h): which faces a map has collapsed.
#include <gtest/gtest.h>

#include "cuv/metrics.h"
#include "island_steps.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

TEST(Metrics, FacesSqueezedToSliversAreCollapsedAndNotFlipped) {
  constexpr int n = 6;
  const SteppedIsland p = step1(grid(n));  // flat: x, y as UVs is isometric
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::LocalFrames& frames = p.prepared[0].frames;
  cuv::MatX2d uv(mesh.n_vertices(), 2);
  std::vector<int> column(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Eigen::Vector3d x = p.prepared[0].scale * Eigen::Vector3d(mesh.point(v).data());
    uv.row(v.idx()) << x.x(), x.y();
    column[v.idx()] = p.islands[0].source_vertex[v.idx()] % (n + 1);
  }
  EXPECT_TRUE(cuv::collapsed_faces(mesh, frames, uv).empty());

  // column 2 moved onto column 1, 1e-10 of a cell to its right: the strip
  // between them keeps a positive area, 1e-10 of its own
  const double cell = 1.0 / n;
  for (auto v : mesh.vertices())
    if (column[v.idx()] == 2) uv(v.idx(), 0) -= cell * (1 - 1e-10);
  const std::vector<int> collapsed = cuv::collapsed_faces(mesh, frames, uv);
  EXPECT_EQ(collapsed.size(), 2u * n);
  for (int f : collapsed) {
    int in_strip = 0;
    for (auto v : mesh.fv_range(mesh.face_handle(f))) in_strip += column[v.idx()] == 1 || column[v.idx()] == 2;
    EXPECT_EQ(in_strip, 3) << "face " << f;
    EXPECT_GT(cuv::signed_uv_area(mesh, uv, mesh.face_handle(f)), 0.0);
  }
  EXPECT_TRUE(cuv::flipped_faces(mesh, uv).empty());
}

}  // namespace
}  // namespace cuv_test
