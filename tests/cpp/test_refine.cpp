// The flip-free refinement where the paper's re-weighting stalls.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "cuv/edge_rows.h"
#include "cuv/frames.h"
#include "cuv/injectivity.h"
#include "cuv/metrics.h"
#include "cuv/refine.h"
#include "cuv/step_setup.h"
#include "cuv/rotations.h"
#include "cuv/solve_island.h"
#include "cuv/tutte.h"
#include "cuv/untangle.h"
#include "geometry_checks.h"
#include "island_steps.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

using Prepared = SteppedIsland;

// Step 2 with the default re-weighting, on island 0.
cuv::InjectivityOutcome reweight(const Prepared& p) {
  cuv::Stitcher stitcher(p.islands[0].mesh, p.prepared[0].frames, p.theta, &p.lowered[0], true);
  return cuv::stitch_without_flips(stitcher, p.islands[0].mesh, cuv::Options{});
}

// Step 2 once, without re-weighting, on island 0.
cuv::InjectivityOutcome step2_once(const Prepared& p) {
  cuv::Stitcher stitcher(p.islands[0].mesh, p.prepared[0].frames, p.theta, &p.lowered[0], true);
  cuv::Options once;
  once.max_iterations = 0;
  return cuv::stitch_without_flips(stitcher, p.islands[0].mesh, once);
}

// Signed areas computed here, not by the library.
int flipped(const cuv::TriMesh& mesh, const cuv::MatX2d& uv) {
  int n = 0;
  for (auto f : mesh.faces()) {
    auto fv = mesh.cfv_iter(f);
    const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
    const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(c) - uv.row(a);
    n += !(e1.x() * e2.y() - e1.y() * e2.x() > 0);
  }
  return n;
}

TEST(Refine, TutteStartIsFlipFreeWithHoles) {
  Prepared p = step1(spherical_band(5, 30));
  const auto uv = cuv::tutte_embedding(p.islands[0].mesh, p.prepared[0].topology);
  EXPECT_EQ(flipped(p.islands[0].mesh, uv), 0);
}

TEST(Refine, RemovesTheFlipsReweightingCannot) {
  cuv::MeshInput in = sphere_with_hole(16, 32, 0.06);  // nearly closed: +5 re-weighting stalls
  Prepared p = step1(in);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::InjectivityOutcome reweighted = reweight(p);
  ASSERT_GT(flipped(mesh, reweighted.uv), 0);

  const cuv::MatX2d start = cuv::tutte_embedding(mesh, p.prepared[0].topology);
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  const cuv::RefineResult r = cuv::refine_flip_free(mesh, frames, rows, start, 200);
  EXPECT_EQ(flipped(mesh, r.uv), 0);
  EXPECT_TRUE(r.uv.allFinite());
  EXPECT_LT(r.energy_end, r.energy_start);
}

TEST(Refine, KeepsConstraintRowsExact) {
  cuv::MeshInput in = sphere_with_hole(12, 24, 0.3);
  cuv::Constraint hole;
  hole.type = cuv::ConstraintType::Circle;
  hole.closed = true;
  for (int s = 0; s < 24; ++s) hole.vertices.push_back(s);
  cuv::Constraint line;
  line.type = cuv::ConstraintType::Line;
  for (int r = 3; r < 9; ++r) line.vertices.push_back(r * 24 + 5);
  in.constraints = {hole, line};
  Prepared p = step1(in);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  const cuv::RefineResult r =
      cuv::refine_flip_free(mesh, frames, rows, cuv::tutte_embedding(mesh, p.prepared[0].topology), 300);
  EXPECT_EQ(flipped(mesh, r.uv), 0);
  // the rows measured here: every constrained edge equals alpha times its target
  // up to the solver's scales, i.e. the circle's vertices are concyclic and the line straight
  Eigen::MatrixXd uv(in.vertices.rows(), 2);
  const auto& island = p.islands[0];
  for (size_t v = 0; v < island.source_vertex.size(); ++v) uv.row(island.source_vertex[v]) = r.uv.row(v);
  EXPECT_LT(circle_residual(uv, hole.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line.vertices), 1e-9);
}

// Two lines from the middle of a flat grid, the second to turn 350 degrees
// from the first: the quarter between them opens to 350 degrees and the
// rest closes to 10. No attempt of the whole-island stage comes out
// flip-free, and the untangling leaves 5 faces flipped where re-weighting
// left 52, but only by shrinking the second line to 1e-7 of its size: that
// map is not kept, and the lines keep their lengths.
TEST(Refine, AnUntangledMapThatShrinksALineToNothingIsNotKept) {
  constexpr int n = 16;
  cuv::MeshInput in = grid(n);
  const std::vector<int> right = grid_row(n, n / 2, n / 2, n / 2 + 5), up = grid_column(n, n / 2, n / 2, n / 2 + 5);
  cuv::Constraint a, b, turn;
  a.type = b.type = cuv::ConstraintType::Line;
  a.vertices = right;
  b.vertices = up;
  turn.type = cuv::ConstraintType::Angle;
  turn.edges = {{{right[0], right[1]}, {up[0], up[1]}}};
  turn.degrees = 350;
  in.constraints = {a, b, turn};
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_GT(count_flipped(r), 0);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(line_residual(uv, right), 1e-9);
  EXPECT_LT(line_residual(uv, up), 1e-9);
  EXPECT_NEAR(uv_angle(uv, right[0], right[1], up[0], up[1]), -10 * M_PI / 180, 1e-9);  // 350 degrees
  auto length = [&](const std::vector<int>& chain) { return (uv.row(chain.back()) - uv.row(chain.front())).norm(); };
  EXPECT_GT(length(up), 0.1 * length(right));  // the same 3D length
}

}  // namespace
}  // namespace cuv_test

namespace cuv_test {
namespace {

TEST(Refine, UnwrapIsFlipFreeWhereReweightingStalls) {
  const cuv::MeshInput in = sphere_with_hole(16, 32, 0.06);
  cuv::Options reweighting_only;
  reweighting_only.refine = false;
  EXPECT_GT(count_flipped(cuv::unwrap(in, reweighting_only)), 0);
  const cuv::Result r = cuv::unwrap(in);  // default: refinement after re-weighting
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
  EXPECT_EQ(r.islands.at(0).stage, "refinement");
}

TEST(Refine, MinimiseDistortionKeepsConstraintsAndLowersStretch) {
  cuv::MeshInput in = sphere_with_hole(12, 24, 0.5);
  cuv::Constraint line;
  line.type = cuv::ConstraintType::Line;
  for (int r = 2; r < 10; ++r) line.vertices.push_back(r * 24 + 3);
  in.constraints = {line};
  const cuv::Result plain = cuv::unwrap(in);
  cuv::Options o;
  o.minimize_distortion = true;
  const cuv::Result low = cuv::unwrap(in, o);
  EXPECT_EQ(count_flipped(low), 0);
  EXPECT_LT(line_residual(vertex_uv(in, low), line.vertices), 1e-9);
  EXPECT_LT(low.distortion.isometric, plain.distortion.isometric);
}

}  // namespace
}  // namespace cuv_test

namespace cuv_test {
namespace {

// A nearly closed sphere with its hole held to a circle and two meridians
// held straight: re-weighting alone leaves flips, and the Tutte start is far
// from the rows; untangling with the rows hard must end flip-free with every
// row exact.
cuv::MeshInput constrained_nearly_closed_sphere(cuv::Constraint* circle, cuv::Constraint* line1,
                                                cuv::Constraint* line2) {
  cuv::MeshInput in = sphere_with_hole(16, 32, 0.06);
  circle->type = cuv::ConstraintType::Circle;
  circle->closed = true;
  for (int s = 0; s < 32; ++s) circle->vertices.push_back(s);
  line1->type = line2->type = cuv::ConstraintType::Line;
  for (int r = 3; r < 13; ++r) {
    line1->vertices.push_back(r * 32 + 5);
    line2->vertices.push_back(r * 32 + 21);
  }
  in.constraints = {*circle, *line1, *line2};
  return in;
}

// The sphere above after step 1 and the default re-weighting, which leaves
// faces flipped.
struct StalledSphere {
  cuv::Constraint circle, line1, line2;
  cuv::MeshInput in;
  Prepared p;
  cuv::InjectivityOutcome reweighted;
  StalledSphere() : in(constrained_nearly_closed_sphere(&circle, &line1, &line2)), p(step1(in)) {
    reweighted = reweight(p);
  }
};

TEST(Refine, UntangleKeepsRowsExactWhereReweightingStalls) {
  const StalledSphere s;
  const cuv::Constraint &circle = s.circle, &line1 = s.line1, &line2 = s.line2;
  const cuv::MeshInput& in = s.in;
  const Prepared& p = s.p;
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::InjectivityOutcome& reweighted = s.reweighted;
  ASSERT_GT(flipped(mesh, reweighted.uv), 0);

  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  ASSERT_GT(rows.C.rows(), 0);
  const cuv::UntangleResult u = cuv::untangle(mesh, frames, rows, reweighted.uv, 200);
  EXPECT_TRUE(u.success);
  EXPECT_EQ(flipped(mesh, u.uv), 0);
  EXPECT_TRUE((u.alpha.array() > 0).all());
  // the rows, and the chains measured from the UVs
  Eigen::VectorXd x(rows.C.cols());
  x << u.uv.col(0), u.uv.col(1), u.alpha;
  EXPECT_LT((rows.C * x - rows.d).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::MatrixXd uv(in.vertices.rows(), 2);
  const auto& island = p.islands[0];
  for (size_t v = 0; v < island.source_vertex.size(); ++v) uv.row(island.source_vertex[v]) = u.uv.row(v);
  EXPECT_LT(circle_residual(uv, circle.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line1.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line2.vertices), 1e-9);

  // the refinement from there keeps all of it and lowers the energy
  const cuv::RefineResult r = cuv::refine_flip_free(mesh, frames, rows, u.uv, 50);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(flipped(mesh, r.uv), 0);
  EXPECT_LT(r.energy_end, r.energy_start);
  for (size_t v = 0; v < island.source_vertex.size(); ++v) uv.row(island.source_vertex[v]) = r.uv.row(v);
  EXPECT_LT(circle_residual(uv, circle.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line1.vertices), 1e-9);
}

// The island's rows and a pin at uv on every vertex `pinned` marks, as a
// repair patch has them for its fixed vertices (local_repair.cpp).
cuv::EdgeRows with_pins(const cuv::EdgeRows& rows, const cuv::MatX2d& uv, const std::vector<char>& pinned) {
  const int n = static_cast<int>(uv.rows());
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < rows.C.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(rows.C, k); it; ++it)
      entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
  cuv::EdgeRows out = rows;
  std::vector<double> d(rows.d.data(), rows.d.data() + rows.d.size());
  for (int v = 0; v < n; ++v)
    for (int axis = 0; axis < 2 && pinned[v]; ++axis) {
      entries.emplace_back(static_cast<int>(d.size()), axis * n + v, 1.0);
      d.push_back(uv(v, axis));
      out.owner.push_back(-1);
    }
  out.C.resize(static_cast<Eigen::Index>(d.size()), rows.C.cols());
  out.C.setFromTriplets(entries.begin(), entries.end());
  out.d = Eigen::Map<Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  return out;
}

// The refinement of a patch: its pinned vertices stay out of the steps'
// system (step_system.h) and where they are, its constraint rows hold.
TEST(Refine, RefinementLeavesPinsWhereTheyAreAndKeepsTheRows) {
  const StalledSphere s;
  const Prepared& p = s.p;
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  const cuv::UntangleResult u = cuv::untangle(mesh, frames, rows, s.reweighted.uv, 200);
  ASSERT_TRUE(u.success);
  const int n = static_cast<int>(mesh.n_vertices());
  std::vector<char> pinned(n, 0);
  for (int v = 0; v < n; v += 3) pinned[v] = 1;
  const cuv::EdgeRows pinned_rows = with_pins(rows, u.uv, pinned);

  const cuv::RefineResult r = cuv::refine_flip_free(mesh, frames, pinned_rows, u.uv, 20);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(flipped(mesh, r.uv), 0);
  EXPECT_LT(r.energy_end, r.energy_start);
  double moved = 0;
  for (int v = 0; v < n; ++v)
    if (pinned[v]) EXPECT_LT((r.uv.row(v) - u.uv.row(v)).norm(), 1e-12) << "vertex " << v;
    else moved = std::max(moved, (r.uv.row(v) - u.uv.row(v)).norm());
  EXPECT_GT(moved, 1e-6);  // the rest did move
  Eigen::MatrixXd uv(s.in.vertices.rows(), 2);
  const auto& island = p.islands[0];
  for (size_t v = 0; v < island.source_vertex.size(); ++v) uv.row(island.source_vertex[v]) = r.uv.row(v);
  EXPECT_LT(circle_residual(uv, s.circle.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, s.line1.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, s.line2.vertices), 1e-9);
}

// The refinement of an untangled patch takes the untangling's solver
// (local_repair.cpp): its analysis serves, but its last factor (the
// untangling energy's) does not precondition the first SLIM step, which is
// the step of a solver of the refinement's own. A system this large (over
// 2000 unknowns) would otherwise take that factor by CG.
TEST(Refine, RefinementWithTheUntanglingsSolverStartsFromAFactorOfItsOwn) {
  Prepared p = step1(sphere_with_hole(32, 64, 0.06));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::InjectivityOutcome first = step2_once(p);
  ASSERT_GT(flipped(mesh, first.uv), 0);
  const int n = static_cast<int>(mesh.n_vertices());
  ASSERT_GT(2 * n, 2000);
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, p.prepared[0].frames, p.theta, p.lowered[0], true);
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);
  cuv::UntangleSchedule plan;
  const cuv::UntangleResult u = cuv::untangle(faces, n, rows, first.uv, 200, nullptr, &plan);
  ASSERT_TRUE(u.success);
  ASSERT_TRUE(plan.setup && plan.setup->solver);
  const int factorized = plan.setup->solver->factorizations();

  const cuv::RefineResult own = cuv::refine_flip_free(faces, n, rows, u.uv, 1);
  const cuv::RefineResult shared = cuv::refine_flip_free(faces, n, rows, u.uv, 1, 1e-6, plan.setup);
  ASSERT_TRUE(own.success);
  ASSERT_TRUE(shared.success);
  EXPECT_EQ(plan.setup->solver->factorizations(), factorized + 1);  // the refinement's first matrix, with it
  const double diagonal = (own.uv.colwise().maxCoeff() - own.uv.colwise().minCoeff()).norm();
  EXPECT_LT((shared.uv - own.uv).cwiseAbs().maxCoeff(), 1e-12 * diagonal);

  // and its later, rougher steps still lower the energy without a flip
  const cuv::RefineResult more = cuv::refine_flip_free(faces, n, rows, u.uv, 3, 1e-6, plan.setup);
  ASSERT_TRUE(more.success);
  EXPECT_EQ(flipped(mesh, more.uv), 0);
  EXPECT_LT(more.energy_end, shared.energy_end);
}

// A refinement run to convergence (minimize_distortion) on an island of
// over 2000 unknowns factorises every matrix, and so stops by its
// tolerance: with the repair's rougher solves (CG to half the residual)
// it crept on here for all 100 iterations, and on real meshes stopped far
// short of the minimum (refine.cpp, ProxySteps).
TEST(Refine, RefinementToConvergenceStopsByItsTolerance) {
  Prepared p = step1(sphere_with_hole(24, 48, 0.06));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  ASSERT_GT(2 * static_cast<int>(mesh.n_vertices()), 2000);
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  const cuv::MatX2d start = cuv::tutte_embedding(mesh, p.prepared[0].topology);
  const cuv::RefineResult r = cuv::refine_flip_free(mesh, frames, rows, start, 100);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(flipped(mesh, r.uv), 0);
  EXPECT_LT(r.energy_end, r.energy_start);
  EXPECT_LT(r.iterations, 100);
}

// An untangling stopped at its tail (UntangleSchedule) and resumed from
// where it stopped, with the eps it stopped at, is the run that never
// stopped: local_repair.cpp relies on it when the tail's sub-patch fails.
TEST(Refine, UntangleStoppedAndResumedGoesOnAsOneRun) {
  const StalledSphere s;
  const Prepared& p = s.p;
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::InjectivityOutcome& reweighted = s.reweighted;
  const int before = flipped(mesh, reweighted.uv);
  ASSERT_GT(before, 2);
  const cuv::EdgeRows rows = cuv::build_edge_rows(mesh, frames, p.theta, p.lowered[0], true);
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, frames);
  const int n = static_cast<int>(mesh.n_vertices());

  const cuv::UntangleResult whole = cuv::untangle(faces, n, rows, reweighted.uv, 200);
  ASSERT_TRUE(whole.success);
  cuv::UntangleSchedule plan;
  plan.stop_at = before - 1;
  const cuv::UntangleResult first = cuv::untangle(faces, n, rows, reweighted.uv, 200, nullptr, &plan);
  ASSERT_TRUE(plan.stopped);
  EXPECT_FALSE(first.success);
  ASSERT_FALSE(plan.short_faces.empty());
  EXPECT_LE(static_cast<int>(plan.short_faces.size()), plan.stop_at);
  EXPECT_EQ(static_cast<int>(plan.short_faces.size()), flipped(mesh, first.uv));
  EXPECT_GT(plan.eps, 0.0);

  plan.stop_at = 0;
  const cuv::UntangleResult rest =
      cuv::untangle(faces, n, rows, first.uv, 200 - first.iterations, nullptr, &plan);
  EXPECT_FALSE(plan.stopped);
  EXPECT_TRUE(rest.success);
  EXPECT_EQ(flipped(mesh, rest.uv), 0);
  EXPECT_EQ(first.iterations + rest.iterations, whole.iterations);
  // (the same steps from a re-projected start: equal to round-off, grown
  // over the 8 steps that follow: 6e-7 of the diagonal with CHOLMOD's
  // switch to supernodal at 40 flops per factor entry, 1.05e-6 at 80)
  const double diagonal = (whole.uv.colwise().maxCoeff() - whole.uv.colwise().minCoeff()).norm();
  EXPECT_LT((rest.uv - whole.uv).cwiseAbs().maxCoeff(), 1e-5 * diagonal);
}

// With every vertex pinned nothing can come right: the untangling gives up
// after its patience (40 iterations), or after stuck_patience where a stuck
// cluster need not be tried for long (local_repair.cpp, StuckCluster::give_up).
TEST(Refine, UntangleThatUnflipsNothingGivesUpAfterTheStuckPatience) {
  Prepared p = step1(sphere_with_hole(12, 24, 0.3));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::InjectivityOutcome first = step2_once(p);
  const int before = flipped(mesh, first.uv);
  ASSERT_GT(before, 0);
  const int n = static_cast<int>(mesh.n_vertices());
  cuv::EdgeRows pins;
  std::vector<Eigen::Triplet<double>> entries;
  pins.d.resize(2 * n);
  for (int axis = 0; axis < 2; ++axis)
    for (int v = 0; v < n; ++v) {
      entries.emplace_back(axis * n + v, axis * n + v, 1.0);
      pins.d(axis * n + v) = first.uv(v, axis);
      pins.owner.push_back(-1);
    }
  pins.C.resize(2 * n, 2 * n);
  pins.C.setFromTriplets(entries.begin(), entries.end());
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);

  const cuv::UntangleResult patient = cuv::untangle(faces, n, pins, first.uv, 200);
  EXPECT_FALSE(patient.success);
  EXPECT_EQ(patient.iterations, 40);
  cuv::UntangleSchedule plan;
  plan.stuck_patience = 10;
  const cuv::UntangleResult quick = cuv::untangle(faces, n, pins, first.uv, 200, nullptr, &plan);
  EXPECT_FALSE(quick.success);
  EXPECT_EQ(quick.iterations, 10);
  EXPECT_EQ(quick.flipped_best, quick.flipped_start);
  EXPECT_EQ(flipped(mesh, quick.uv), before);  // nothing moved
}

// Where a few faces can come right and the rest cannot, the untangling
// gives up right_patience iterations after its last new fewest count of
// short faces (the local repair's patches: kRightPatience), else 40 after:
// the same steps up to there.
TEST(Refine, UntangleThatStopsImprovingGivesUpAfterTheRightPatience) {
  Prepared p = step1(sphere_with_hole(12, 24, 0.3));
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const cuv::InjectivityOutcome first = step2_once(p);
  ASSERT_GT(flipped(mesh, first.uv), 2);
  // every vertex pinned but the corners of one flipped face
  std::vector<char> free(mesh.n_vertices(), 0);
  for (auto v : mesh.fv_range(mesh.face_handle(first.flipped.at(0)))) free[v.idx()] = 1;
  const int n = static_cast<int>(mesh.n_vertices());
  cuv::EdgeRows pins;
  std::vector<Eigen::Triplet<double>> entries;
  for (int axis = 0; axis < 2; ++axis)
    for (int v = 0; v < n; ++v) {
      if (free[v]) continue;
      entries.emplace_back(static_cast<int>(pins.owner.size()), axis * n + v, 1.0);
      pins.owner.push_back(-1);
    }
  pins.C.resize(static_cast<Eigen::Index>(pins.owner.size()), 2 * n);
  pins.C.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd x(2 * n);  // [u; v], as untangle() orders its unknowns
  x << first.uv.col(0), first.uv.col(1);
  pins.d = pins.C * x;
  const std::vector<cuv::FaceGeometry> faces = cuv::face_geometry(mesh, p.prepared[0].frames);

  const cuv::UntangleResult patient = cuv::untangle(faces, n, pins, first.uv, 200);
  ASSERT_FALSE(patient.success);
  ASSERT_LT(patient.flipped_best, patient.flipped_start);  // some came right
  cuv::UntangleSchedule plan;
  plan.right_patience = 5;
  const cuv::UntangleResult quick = cuv::untangle(faces, n, pins, first.uv, 200, nullptr, &plan);
  EXPECT_FALSE(quick.success);
  EXPECT_EQ(quick.flipped_best, patient.flipped_best);
  EXPECT_EQ(patient.iterations - quick.iterations, 40 - 5);
  for (int v = 0; v < n; ++v)  // the pinned vertices stayed (to round-off)
    if (!free[v]) EXPECT_LT((quick.uv.row(v) - first.uv.row(v)).norm(), 1e-12) << "vertex " << v;
}

TEST(Refine, UnwrapWithConstraintsIsFlipFreeWhereReweightingStalls) {
  cuv::Constraint circle, line1, line2;
  const cuv::MeshInput in = constrained_nearly_closed_sphere(&circle, &line1, &line2);
  cuv::Options reweighting_only;
  reweighting_only.refine = false;
  EXPECT_GT(count_flipped(cuv::unwrap(in, reweighting_only)), 0);
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_EQ(count_flipped(r), 0);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(circle_residual(uv, circle.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line1.vertices), 1e-9);
  EXPECT_LT(line_residual(uv, line2.vertices), 1e-9);
  EXPECT_EQ(r.islands.at(0).stage.rfind("untangle", 0), 0u);
  EXPECT_GT(r.islands.at(0).refine_iterations, 0);
}

TEST(Refine, TheWholeIslandUntanglingGivesTheSameMapOnOneThreadAndOnTwo) {
  // On two threads the untangling from the Tutte map runs beside the one
  // from the re-weighted map (refine_stage.cpp); the stage takes them in
  // that order either way.
  cuv::Constraint circle, line1, line2;
  const cuv::MeshInput in = constrained_nearly_closed_sphere(&circle, &line1, &line2);
  cuv::Options one, two;
  one.threads = 1;
  two.threads = 2;
  const cuv::Result a = cuv::unwrap(in, one), b = cuv::unwrap(in, two);
  ASSERT_EQ(a.islands.at(0).stage.rfind("untangle", 0), 0u);
  EXPECT_EQ(a.islands.at(0).stage, b.islands.at(0).stage);
  EXPECT_EQ(a.islands.at(0).refine_iterations, b.islands.at(0).refine_iterations);
  EXPECT_EQ(count_flipped(b), 0);
  EXPECT_LT((a.uv - b.uv).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace cuv_test
