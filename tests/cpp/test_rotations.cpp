// Step 1: the rotations make every cycle of unfoldings close up in the plane.
#include <gtest/gtest.h>

#include <cmath>

#include "cuv/frames.h"
#include "cuv/homology.h"
#include "cuv/islands.h"
#include "cuv/rotations.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

// Sum of (unfolding + w) around each interior vertex, walked counter-
// clockwise, computed independently of the solver's row assembly.
double worst_vertex_holonomy(const cuv::TriMesh& mesh, const cuv::LocalFrames& frames,
                             const std::vector<double>& w) {
  double worst = 0;
  for (auto v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    double total = 0;
    for (auto h : mesh.voh_range(v)) {
      const auto x = mesh.prev_halfedge_handle(h);  // crossed from face(h) to the next face
      total += cuv::unfolding_rotation(mesh, frames, x) +
               cuv::crossing_sign(mesh, x) * w[mesh.edge_handle(x).idx()];
    }
    worst = std::max(worst, std::abs(std::remainder(total, 2 * M_PI)));
  }
  return worst;
}

struct Solved {
  std::vector<cuv::Island> islands;
  cuv::Topology topology;
  cuv::LocalFrames frames;
  std::vector<double> w, theta;
};

Solved solve_step1(const cuv::MeshInput& in) {
  Solved s;
  s.islands = cuv::cut_along_seams(in);
  const cuv::TriMesh& mesh = s.islands.at(0).mesh;
  s.topology = cuv::analyse_topology(s.islands[0]);
  s.frames = cuv::compute_local_frames(mesh);
  s.w = cuv::solve_rotations(cuv::build_rotation_system(mesh, s.frames, s.topology), "test");
  s.theta = cuv::propagate_frames(mesh, s.frames, s.w);
  return s;
}

TEST(Rotations, HolonomyClosesAroundEveryInteriorVertex) {
  const cuv::MeshInput bump = grid(12, [](double x, double y) { return std::sin(3 * x) * y * y; });
  const Solved s = solve_step1(bump);
  const cuv::TriMesh& mesh = s.islands[0].mesh;
  // Without the rotations the fans do not close (the surface is curved) ...
  EXPECT_GT(worst_vertex_holonomy(mesh, s.frames, std::vector<double>(s.w.size(), 0.0)), 1e-3);
  // ... with them they close to round-off, and so does every dual cycle.
  EXPECT_LT(worst_vertex_holonomy(mesh, s.frames, s.w), 1e-9);
  EXPECT_LT(cuv::max_transport_mismatch(mesh, s.frames, s.w, s.theta), 1e-9);
}

TEST(Rotations, HoleLoopTurnsOnceAroundTheHole) {
  const Solved s = solve_step1(spherical_band(5, 30));
  const cuv::TriMesh& mesh = s.islands[0].mesh;
  ASSERT_EQ(s.topology.loops.size(), 2u);
  EXPECT_LT(worst_vertex_holonomy(mesh, s.frames, s.w), 1e-9);
  // Walk the hole with the hole on the left (its boundary halfedges): the UV
  // polygon must turn by +2 pi (-2 pi with the surface on the left).
  const auto& hole = s.topology.loops[1 - s.topology.outer_loop];
  double turning = 0;
  for (size_t i = 0; i < hole.size(); ++i) {
    auto direction = [&](cuv::TriMesh::HalfedgeHandle hb) {
      const auto h = mesh.opposite_halfedge_handle(hb);  // inside the surface, reversed
      return s.theta[mesh.face_handle(h).idx()] + s.frames.halfedge_angle[h.idx()] + M_PI;
    };
    turning += std::remainder(direction(hole[(i + 1) % hole.size()]) - direction(hole[i]), 2 * M_PI);
  }
  EXPECT_NEAR(turning, 2 * M_PI, 1e-9);
}

TEST(Rotations, DevelopableSurfaceNeedsNoRotation) {
  const Solved s = solve_step1(cylinder_patch(8, 0.5, 2.0));
  for (double w : s.w) EXPECT_NEAR(w, 0.0, 1e-12);
}

}  // namespace
}  // namespace cuv_test
