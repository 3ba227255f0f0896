// Cutting along seams and the topology of each island.
#include <gtest/gtest.h>

#include "cuv/errors.h"
#include "cuv/homology.h"
#include "cuv/islands.h"
#include "cuv/solve_island.h"
#include "cuv/validate.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

TEST(Islands, SeamAlongATubeGivesOneIslandWithOneLoop) {
  const cuv::MeshInput in = open_tube_with_seam(3, 8);
  auto islands = cuv::cut_along_seams(in);
  ASSERT_EQ(islands.size(), 1u);
  // the 4 seam vertices appear once per side
  EXPECT_EQ(islands[0].mesh.n_vertices(), static_cast<size_t>(in.vertices.rows() + 4));
  const cuv::Topology t = cuv::analyse_topology(islands[0]);
  EXPECT_EQ(t.loops.size(), 1u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.euler_characteristic, 1);
}

TEST(Islands, TubeWithoutSeamIsAnAnnulus) {
  cuv::MeshInput in = open_tube_with_seam(3, 8);
  in.seams.resize(0, 2);
  auto islands = cuv::cut_along_seams(in);
  const cuv::Topology t = cuv::analyse_topology(islands[0]);
  EXPECT_EQ(t.loops.size(), 2u);
  EXPECT_EQ(t.euler_characteristic, 0);
}

TEST(Islands, ClosedSurfaceIsAnErrorNamingTheIsland) {
  auto islands = cuv::cut_along_seams(octahedron());
  try {
    cuv::analyse_topology(islands[0]);
    FAIL() << "no error";
  } catch (const cuv::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "island 0 (8 faces, e.g. face 0) has no boundary: mark seams to cut the closed "
                 "surface open");
  }
}

TEST(Islands, HandleIsAnErrorNamingTheIsland) {
  cuv::MeshInput in = torus(8, 12);
  in.triangles.conservativeResize(in.triangles.rows() - 1, 3);  // punch a hole
  auto islands = cuv::cut_along_seams(in);
  EXPECT_THROW(
      {
        try {
          cuv::analyse_topology(islands[0]);
        } catch (const cuv::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("has 1 handle(s)"), std::string::npos);
          throw;
        }
      },
      cuv::InputError);
}

TEST(Islands, BowTieVertexIsSplitNotAnError) {
  // two triangles touching at vertex 0 only
  cuv::MeshInput in;
  in.vertices.resize(5, 3);
  in.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  in.triangles.resize(2, 3);
  in.triangles << 0, 1, 2, 0, 3, 4;
  cuv::validate_input(in);
  EXPECT_EQ(cuv::cut_along_seams(in).size(), 2u);
}

TEST(Islands, MeshBuiltBesideItsFramesIsTheCutIslandPrepared) {
  // Past kFramesBesideFaces faces, so that two threads build the mesh and
  // the faces' frames side by side; the seam makes two sides of one vertex.
  const cuv::MeshInput in = open_tube_with_seam(30, 40);
  ASSERT_GE(static_cast<size_t>(in.triangles.rows()), cuv::kFramesBesideFaces);
  const cuv::EdgeTable edges(in.triangles);
  std::vector<cuv::Island> cut = cuv::cut_along_seams(in, edges);
  ASSERT_EQ(cut.size(), 1u);
  const cuv::PreparedIsland want = cuv::prepare_island(cut[0]);
  const cuv::TriMesh& a = cut[0].mesh;
  for (int threads : {1, 2}) {
    std::vector<cuv::Island> parts = cuv::partition_along_seams(in, edges);
    const cuv::PreparedIsland got = cuv::build_and_prepare_island(parts[0], in.vertices, threads);
    const cuv::TriMesh& b = parts[0].mesh;
    EXPECT_EQ(got.scale, want.scale);
    ASSERT_EQ(b.n_halfedges(), a.n_halfedges());
    for (auto h : a.halfedges()) {
      EXPECT_EQ(b.to_vertex_handle(h), a.to_vertex_handle(h));
      EXPECT_EQ(b.next_halfedge_handle(h), a.next_halfedge_handle(h));
      EXPECT_EQ(b.face_handle(h), a.face_handle(h));
    }
    for (auto v : a.vertices()) EXPECT_EQ(b.point(v), a.point(v));  // normalised alike, bit for bit
    EXPECT_EQ(got.frames.corner, want.frames.corner);
    EXPECT_EQ(got.frames.angle, want.frames.angle);
    EXPECT_EQ(got.frames.cot, want.frames.cot);
    EXPECT_EQ(got.frames.area, want.frames.area);
    EXPECT_EQ(got.frames.halfedge_angle, want.frames.halfedge_angle);
    EXPECT_EQ(got.frames.halfedge_corner_angle, want.frames.halfedge_corner_angle);
    EXPECT_EQ(got.topology.loops, want.topology.loops);
    EXPECT_EQ(got.topology.outer_loop, want.topology.outer_loop);
  }
}

}  // namespace
}  // namespace cuv_test
