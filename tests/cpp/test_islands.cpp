// Cutting along seams and the topology of each island.
#include <gtest/gtest.h>

#include <numeric>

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

// OpenMesh's own way, as build_island_mesh did before it built from twin_side.
cuv::TriMesh built_by_add_face(const cuv::Island& island, const cuv::TriMesh& points_from) {
  cuv::TriMesh mesh;
  for (auto v : points_from.vertices()) mesh.add_vertex(points_from.point(v));
  for (const auto& cv : island.corner_vertex)
    mesh.add_face(mesh.vertex_handle(cv[0]), mesh.vertex_handle(cv[1]), mesh.vertex_handle(cv[2]));
  return mesh;
}

// The triangles in another order (every 7th of them cyclically, or the
// next stride prime to their count, so that each comes once), which makes
// add_face join fans that grew apart.
cuv::MeshInput shuffled(cuv::MeshInput in) {
  const Eigen::Index m = in.triangles.rows();
  Eigen::Index stride = 7;
  while (m > 1 && std::gcd(stride, m) != 1) ++stride;
  cuv::MatX3i t(m, 3);
  for (Eigen::Index k = 0; k < m; ++k) t.row(k) = in.triangles.row((stride * k) % m);
  in.triangles = t;
  return in;
}

TEST(Islands, MeshIsTheOneAddFaceBuildsHandleForHandle) {
  // one seam edge inside a grid (glued at both ends: it opens nothing), a
  // seam across a grid (two islands), a tube's seam, a sphere's hole, a bow tie
  cuv::MeshInput idle = grid(6);
  idle.seams.resize(1, 2);
  idle.seams << grid_vertex(6, 2, 3), grid_vertex(6, 3, 3);
  cuv::MeshInput across = grid(6);
  const std::vector<int> column = grid_column(6, 3, 0, 6);
  across.seams.resize(static_cast<Eigen::Index>(column.size()) - 1, 2);
  for (size_t k = 0; k + 1 < column.size(); ++k) across.seams.row(k) << column[k], column[k + 1];
  cuv::MeshInput bow_tie;
  bow_tie.vertices.resize(5, 3);
  bow_tie.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  bow_tie.triangles.resize(2, 3);
  bow_tie.triangles << 0, 1, 2, 0, 3, 4;
  size_t islands_seen = 0;
  for (const cuv::MeshInput& in : {idle, across, open_tube_with_seam(6, 10), sphere_with_hole(8, 12, 0.3),
                                   shuffled(sphere_with_hole(8, 12, 0.3)), shuffled(open_tube_with_seam(6, 10)),
                                   bow_tie}) {
    cuv::validate_input(in);
    for (const cuv::Island& island : cuv::cut_along_seams(in)) {
      ++islands_seen;
      const cuv::TriMesh& got = island.mesh;
      const cuv::TriMesh want = built_by_add_face(island, got);
      ASSERT_EQ(got.n_vertices(), want.n_vertices());
      ASSERT_EQ(got.n_halfedges(), want.n_halfedges());
      ASSERT_EQ(got.n_faces(), want.n_faces());
      for (auto h : want.halfedges()) {
        EXPECT_EQ(got.to_vertex_handle(h), want.to_vertex_handle(h));
        EXPECT_EQ(got.next_halfedge_handle(h), want.next_halfedge_handle(h));
        EXPECT_EQ(got.prev_halfedge_handle(h), want.prev_halfedge_handle(h));
        EXPECT_EQ(got.face_handle(h), want.face_handle(h));
      }
      for (auto v : want.vertices()) EXPECT_EQ(got.halfedge_handle(v), want.halfedge_handle(v));
      for (auto f : want.faces()) EXPECT_EQ(got.halfedge_handle(f), want.halfedge_handle(f));
    }
  }
  EXPECT_EQ(islands_seen, 9u);  // the seam across and the bow tie make two each
}

}  // namespace
}  // namespace cuv_test
