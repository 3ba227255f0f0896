// Repairing flipped faces where they are (local_repair.h): a sphere cap with
// a small hole flips a ring of faces around the hole after step 2.
#include <gtest/gtest.h>

#include "cuv/cancel.h"
#include "cuv/edge_rows.h"
#include "cuv/injectivity.h"
#include "cuv/local_repair.h"
#include "cuv/parallel.h"
#include "cuv/refine.h"
#include "cuv/refine_stage.h"
#include "cuv/solve_island.h"
#include "geometry_checks.h"
#include "island_steps.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

// Signed areas computed here, not by the library.
std::vector<int> flipped_here(const cuv::TriMesh& mesh, const cuv::MatX2d& uv) {
  std::vector<int> out;
  for (auto f : mesh.faces()) {
    auto fv = mesh.cfv_iter(f);
    const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
    const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(c) - uv.row(a);
    if (!(e1.x() * e2.y() - e1.y() * e2.x() > 0)) out.push_back(f.idx());
  }
  return out;
}

// Edge-ring distance of every vertex from the given faces' corners.
std::vector<int> rings_from(const cuv::TriMesh& mesh, const std::vector<int>& faces) {
  std::vector<int> d(mesh.n_vertices(), -1), frontier;
  for (int f : faces)
    for (auto v : mesh.fv_range(mesh.face_handle(f)))
      if (d[v.idx()] < 0) d[v.idx()] = 0, frontier.push_back(v.idx());
  for (size_t k = 0; k < frontier.size(); ++k)
    for (auto w : mesh.vv_range(mesh.vertex_handle(frontier[k])))
      if (d[w.idx()] < 0) d[w.idx()] = d[frontier[k]] + 1, frontier.push_back(w.idx());
  return d;
}

struct FirstSolve : SteppedIsland {
  cuv::InjectivityOutcome stitched;
};

// Steps 1 and 2 on island 0, without re-weighting.
FirstSolve first_solve(const cuv::MeshInput& in) {
  FirstSolve p;
  static_cast<SteppedIsland&>(p) = step1(in);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  cuv::Stitcher stitcher(mesh, p.prepared[0].frames, p.theta, &p.lowered[0], true);
  cuv::Options once;
  once.max_iterations = 0;
  p.stitched = cuv::stitch_without_flips(stitcher, mesh, once);
  return p;
}

// A cap of `rings` x 2 rings faces with a line along a meridian, from the
// hole outwards over half the rings.
cuv::MeshInput cap_with_meridian(cuv::Constraint* line, int rings = 16, double hole = 0.2) {
  cuv::MeshInput in = sphere_with_hole(rings, 2 * rings, hole);
  line->type = cuv::ConstraintType::Line;
  for (int r = 0; r < rings / 2; ++r) line->vertices.push_back(r * 2 * rings + 7);
  in.constraints = {*line};
  return in;
}

// The vertex farthest (in rings) from the flipped faces `ring`, moved
// `factor` times its distance to a neighbour towards and past it: a second
// cluster, its fan folded. Returns that vertex.
int push_far_vertex(const cuv::TriMesh& mesh, const std::vector<int>& ring, double factor, cuv::MatX2d& uv) {
  const std::vector<int> from_ring = rings_from(mesh, ring);
  const int far = static_cast<int>(std::max_element(from_ring.begin(), from_ring.end()) - from_ring.begin());
  EXPECT_GT(from_ring[far], 6);
  const int next = mesh.cvv_begin(mesh.vertex_handle(far))->idx();
  uv.row(far) += factor * (uv.row(next) - uv.row(far));
  return far;
}

TEST(LocalRepair, UnflipsTheClusterAndLeavesTheRestWhereStep2PutIt) {
  const FirstSolve p = first_solve(sphere_with_hole(16, 32, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const std::vector<int> before = flipped_here(mesh, p.stitched.uv);
  ASSERT_GT(before.size(), 10u);
  ASSERT_LT(before.size(), mesh.n_faces() / 3);

  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  cuv::MatX2d uv = p.stitched.uv;
  std::vector<int> flipped = p.stitched.flipped;
  const cuv::LocalRepair r =
      cuv::repair_flips_locally(mesh, cuv::face_geometry(mesh, p.prepared[0].frames), rows,
                                 cuv::Options{}, uv, flipped);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(flipped.empty());
  EXPECT_TRUE(flipped_here(mesh, uv).empty());
  EXPECT_TRUE(uv.allFinite());
  // every vertex beyond the patch's rings is exactly where step 2 put it
  const std::vector<int> distance = rings_from(mesh, before);
  int kept = 0;
  for (size_t v = 0; v < distance.size(); ++v) {
    if (distance[v] >= 0 && distance[v] <= r.rings()) continue;
    EXPECT_EQ(uv(v, 0), p.stitched.uv(v, 0)) << "vertex " << v;
    EXPECT_EQ(uv(v, 1), p.stitched.uv(v, 1)) << "vertex " << v;
    ++kept;
  }
  EXPECT_GT(kept, 0);
}

// A second cluster far from the ring around the hole: one vertex near the
// south pole pushed across its neighbours folds its fan. Both clusters are
// repaired, each within its own rings.
TEST(LocalRepair, RepairsSeparateClustersEachWhereItIs) {
  const FirstSolve p = first_solve(sphere_with_hole(16, 32, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const std::vector<int> ring = flipped_here(mesh, p.stitched.uv);
  ASSERT_GT(ring.size(), 10u);
  cuv::MatX2d uv = p.stitched.uv;  // its farthest vertex just past a neighbour
  const int far = push_far_vertex(mesh, ring, 1.5, uv);
  const std::vector<int> before = flipped_here(mesh, uv);
  ASSERT_GT(before.size(), ring.size());

  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
  // the clusters on two threads (an island solved alone may use them) and on one
  const cuv::Options options;
  const cuv::IslandContext two_threads{&options, "island 0", 0.0, 2};
  cuv::MatX2d uv_one = uv;
  std::vector<int> flipped = before, flipped_one = before;
  cuv::LocalRepair r;
  {
    const cuv::IslandScope scope(two_threads);
    r = cuv::repair_flips_locally(mesh, faces, rows, options, uv, flipped);
  }
  const cuv::LocalRepair one = cuv::repair_flips_locally(mesh, faces, rows, options, uv_one, flipped_one);
  ASSERT_TRUE(one.success);
  EXPECT_EQ((uv - uv_one).cwiseAbs().maxCoeff(), 0.0);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(flipped_here(mesh, uv).empty());
  const std::vector<int> distance = rings_from(mesh, before);
  int kept = 0;
  for (size_t v = 0; v < distance.size(); ++v) {
    if (static_cast<int>(v) == far || (distance[v] >= 0 && distance[v] <= r.rings())) continue;
    EXPECT_EQ(uv(v, 0), p.stitched.uv(v, 0)) << "vertex " << v;
    EXPECT_EQ(uv(v, 1), p.stitched.uv(v, 1)) << "vertex " << v;
    ++kept;
  }
  EXPECT_GT(kept, 0);
}

// The refinement stage limited to the local repair (RepairScope::local,
// tried early with rows, solve_island.cpp): where the repair fails, the map
// comes back as it went in, even where some cluster was repaired, so that
// re-weighting can go on from it; the full stage goes on to the whole island.
TEST(LocalRepair, LocalScopeLeavesTheMapAsItCameWhereTheRepairFails) {
  const FirstSolve p = first_solve(sphere_with_hole(16, 32, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const std::vector<int> ring = flipped_here(mesh, p.stitched.uv);
  ASSERT_GT(ring.size(), 10u);
  cuv::MatX2d start = p.stitched.uv;  // a second cluster, pushed far across its fan
  push_far_vertex(mesh, ring, 8.0, start);
  const std::vector<int> before = flipped_here(mesh, start);
  ASSERT_GT(before.size(), ring.size());

  cuv::Options options;
  options.untangle_iterations = 1;  // too few for the far cluster
  const cuv::LocalFrames& frames = p.prepared[0].frames;
  cuv::MatX2d uv = start;
  std::vector<int> flipped = before;
  cuv::refine_stage(mesh, frames, p.prepared[0].topology, p.theta, p.lowered[0], options, uv, flipped,
                    cuv::RepairScope::local);
  EXPECT_EQ((uv - start).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(flipped, before);

  cuv::refine_stage(mesh, frames, p.prepared[0].topology, p.theta, p.lowered[0], options, uv, flipped);
  EXPECT_TRUE(flipped.empty());
  EXPECT_TRUE(flipped_here(mesh, uv).empty());
}

// A cluster alone in its round leaves the second thread to the round after
// it, the same faces at twice the rings, run ahead on a copy of the map
// (local_repair.cpp): taken when this round fails, abandoned when it
// succeeds. Either way the map is the one the two rounds give in turn on
// one thread (with the BLAS on one thread, as it is meanwhile). Below: a
// cap with a line whose one cluster, with few Newton steps allowed, fails
// at 2 rings and is repaired at 4; and the plain cap, repaired at 2.
TEST(LocalRepair, RoundRunAheadGivesTheMapOfRoundsInTurn) {
  cuv::Constraint line;
  const cuv::MeshInput lined = cap_with_meridian(&line, 32);
  struct Case {
    cuv::MeshInput in;
    int untangle_iterations, rings;
  };
  for (const Case& c : {Case{lined, 16, 4}, Case{sphere_with_hole(32, 64, 0.2), 200, 2}}) {
    const FirstSolve p = first_solve(c.in);
    const cuv::TriMesh& mesh = p.islands[0].mesh;
    const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
    const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
    cuv::Options options;
    options.untangle_iterations = c.untangle_iterations;
    cuv::MatX2d uv_two = p.stitched.uv, uv_one = p.stitched.uv;
    std::vector<int> flipped_two = p.stitched.flipped, flipped_one = p.stitched.flipped;
    cuv::LocalRepair two;
    {
      const cuv::IslandContext two_threads{&options, "island 0", 0.0, 2};
      const cuv::IslandScope scope(two_threads);
      two = cuv::repair_flips_locally(mesh, faces, rows, options, uv_two, flipped_two);
    }
    cuv::LocalRepair one;
    {
      const cuv::BlasThreads blas(1);  // as beside the round run ahead
      one = cuv::repair_flips_locally(mesh, faces, rows, options, uv_one, flipped_one);
    }
    ASSERT_TRUE(one.success);
    EXPECT_EQ(one.rings(), c.rings);
    ASSERT_TRUE(two.success);
    EXPECT_EQ(two.rings(), one.rings());
    EXPECT_EQ(two.iterations, one.iterations);
    EXPECT_EQ((uv_two - uv_one).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_TRUE(flipped_here(mesh, uv_two).empty());
  }
}

// The first solve's flips repaired with default options on `threads`
// threads (the BLAS on one) and this yield_after, into uv and flipped.
cuv::LocalRepair repair_first_solve(const FirstSolve& p, int threads, int yield_after, cuv::MatX2d& uv,
                                    std::vector<int>& flipped) {
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
  const cuv::Options options;
  uv = p.stitched.uv;
  flipped = p.stitched.flipped;
  const cuv::IslandContext context{&options, "island 0", 0.0, threads};
  const cuv::IslandScope scope(context);
  const cuv::BlasThreads blas(1);
  return cuv::repair_flips_locally(mesh, faces, rows, options, uv, flipped, cuv::StuckCluster::grow,
                                   yield_after);
}

// Where a round has not come right within yield_after untangling
// iterations and the round run beside it has, that one is taken: the
// plain cap, repaired at 2 rings in one Newton step, is repaired at 4 when
// the 2-ring round may take none before it yields; the same map on one
// thread and two, and every face positive.
TEST(LocalRepair, RoundThatHasNotComeRightYieldsToTheOneBesideIt) {
  const FirstSolve p = first_solve(sphere_with_hole(32, 64, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  auto repair = [&](int threads, int yield_after, cuv::MatX2d& uv) {
    std::vector<int> flipped;
    const cuv::LocalRepair r = repair_first_solve(p, threads, yield_after, uv, flipped);
    EXPECT_TRUE(r.success);
    EXPECT_TRUE(flipped.empty());
    EXPECT_TRUE(flipped_here(mesh, uv).empty());
    return r.rings();
  };
  cuv::MatX2d patient, yielded_one, yielded_two;
  EXPECT_EQ(repair(2, cuv::kYieldAfter, patient), 2);
  EXPECT_EQ(repair(1, 0, yielded_one), 4);
  EXPECT_EQ(repair(2, 0, yielded_two), 4);
  EXPECT_EQ((yielded_two - yielded_one).cwiseAbs().maxCoeff(), 0.0);
  // the 4-ring patch moved vertices the 2-ring one kept
  EXPECT_GT((yielded_one - patient).cwiseAbs().maxCoeff(), 0.0);
}

// Where a round has not come right within yield_after iterations and the
// round beside it fails, this round runs again in full: the map of the
// patient repair, at the same rings, on one thread and two. On this small
// cap (992 faces) the cluster's 2-ring patch has 448 faces and its 4-ring
// one is over half the island, too large to try; with yield_after 0 the
// 2-ring round yields at once.
TEST(LocalRepair, RoundWhoseNextRoundFailsRunsAgainInFull) {
  const FirstSolve p = first_solve(sphere_with_hole(16, 32, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  ASSERT_FALSE(p.stitched.flipped.empty());
  auto repair = [&](int threads, int yield_after, cuv::MatX2d& uv) {
    std::vector<int> flipped;
    const cuv::LocalRepair r = repair_first_solve(p, threads, yield_after, uv, flipped);
    EXPECT_TRUE(r.success);
    EXPECT_TRUE(flipped_here(mesh, uv).empty());
    return r;
  };
  cuv::MatX2d patient, rerun_one, rerun_two;
  const cuv::LocalRepair a = repair(2, cuv::kYieldAfter, patient);
  const cuv::LocalRepair b = repair(1, 0, rerun_one);
  const cuv::LocalRepair c = repair(2, 0, rerun_two);
  EXPECT_EQ(a.rings(), 2);
  EXPECT_EQ(a.faces, 448);
  EXPECT_EQ(b.rings(), 2);
  EXPECT_EQ(c.rings(), 2);
  EXPECT_EQ(b.iterations, a.iterations);  // the yielded round's none, then the rerun's
  EXPECT_EQ((rerun_one - patient).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((rerun_two - patient).cwiseAbs().maxCoeff(), 0.0);
}

// A round where a cluster is stuck (its untangling unflips no face) is
// followed by the size after next: a far vertex pushed across its fan,
// with 5 untangling iterations allowed, holds its cluster at 2 rings, and
// the rounds go 2, 8, 16 rings (not 2, 4, 8, 16). The faces reported
// flipped are the ones the map has.
TEST(LocalRepair, RoundWithAStuckClusterSkipsASize) {
  const FirstSolve p = first_solve(sphere_with_hole(40, 80, 0.2));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
  cuv::MatX2d uv = p.stitched.uv;
  push_far_vertex(mesh, flipped_here(mesh, uv), 8.0, uv);
  std::vector<int> flipped = flipped_here(mesh, uv);
  cuv::Options options;
  options.untangle_iterations = 5;
  const cuv::LocalRepair r = cuv::repair_flips_locally(mesh, faces, rows, options, uv, flipped);
  ASSERT_GE(r.sizes.size(), 2u);
  EXPECT_EQ(r.sizes[0], 2);
  EXPECT_EQ(r.sizes[1], 8);
  EXPECT_EQ(flipped, flipped_here(mesh, uv));
}

TEST(LocalRepair, KeepsALineThroughTheClusterStraight) {
  cuv::Constraint line;
  const cuv::MeshInput in = cap_with_meridian(&line);
  const FirstSolve p = first_solve(in);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  ASSERT_GT(flipped_here(mesh, p.stitched.uv).size(), 10u);

  cuv::Options once;
  once.max_iterations = 0;
  const cuv::Result r = cuv::unwrap(in, once);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_EQ(r.islands.at(0).stage, "local untangle");
  EXPECT_LT(line_residual(vertex_uv(in, r), line.vertices), 1e-9);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
}

TEST(LocalRepair, DoesNothingWithoutFlips) {
  const FirstSolve p = first_solve(sphere_with_hole(12, 24, 0.8));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  ASSERT_TRUE(flipped_here(mesh, p.stitched.uv).empty());
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  cuv::MatX2d uv = p.stitched.uv;
  std::vector<int> flipped;
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
  EXPECT_FALSE(cuv::repair_flips_locally(mesh, faces, rows, cuv::Options{}, uv, flipped).success);
  EXPECT_EQ((uv - p.stitched.uv).cwiseAbs().maxCoeff(), 0.0);
}

// A large patch's last few short faces come right on the faces around them
// (local_repair.cpp, kTailFraction): on this cap with a line (335 flipped
// faces in one cluster) the sub-patch finishes the untangling; the map is
// flip-free and the line straight, measured here from the UVs.
TEST(LocalRepair, TheLastShortFacesOfALargePatchComeRightOnASubPatch) {
  cuv::Constraint line;
  const cuv::MeshInput in = cap_with_meridian(&line, 24);
  const FirstSolve p = first_solve(in);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  ASSERT_GT(flipped_here(mesh, p.stitched.uv).size(), 300u);
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  cuv::MatX2d uv = p.stitched.uv;
  std::vector<int> flipped = p.stitched.flipped;
  const cuv::LocalRepair r = cuv::repair_flips_locally(mesh, cuv::face_geometry(mesh, p.prepared[0].frames),
                                                       rows, cuv::Options{}, uv, flipped);
  ASSERT_TRUE(r.success);
  EXPECT_GE(r.tails, 1);
  EXPECT_TRUE(flipped.empty());
  EXPECT_TRUE(flipped_here(mesh, uv).empty());
  Eigen::MatrixXd by_input(in.vertices.rows(), 2);
  const auto& island = p.islands[0];
  for (size_t v = 0; v < island.source_vertex.size(); ++v) by_input.row(island.source_vertex[v]) = uv.row(v);
  EXPECT_LT(line_residual(by_input, line.vertices), 1e-9);
}
}  // namespace
}  // namespace cuv_test
