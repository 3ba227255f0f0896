// Re-weighting (paper §4.2) removes the flips a plain step 2 leaves.
#include <gtest/gtest.h>

#include "cuv/injectivity.h"
#include "geometry_checks.h"
#include "island_steps.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

using Schedule = cuv::Options::Reweighting;

// Step 2 solved once: no re-weighting, no refinement stage.
cuv::Options step2_once() {
  cuv::Options o;
  o.max_iterations = 0;
  o.refine = false;
  return o;
}

// Re-weighting up to its limit, without the refinement stage after it.
cuv::Options reweighting_only() {
  cuv::Options o;
  o.refine = false;
  return o;
}

TEST(Injectivity, SphereWithSmallHoleFlipsWithoutReweightingAndNotWith) {
  const cuv::MeshInput in = sphere_with_hole(12, 24, 0.3);
  const cuv::Options plain = step2_once();
  EXPECT_GT(count_flipped(cuv::unwrap(in, plain)), 0);

  // up to 40 iterations, no refinement stage: the default schedule and the paper's +5
  for (Schedule schedule : {cuv::Options{}.reweighting, Schedule::additive}) {
    cuv::Options options = reweighting_only();
    options.reweighting = schedule;
    const cuv::Result r = cuv::unwrap(in, options);
    EXPECT_EQ(count_flipped(r), 0) << cuv::reweighting_name(schedule);
    EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
    EXPECT_TRUE(r.uv.allFinite());
  }
}

TEST(Injectivity, DefaultScheduleIsMultiplicative) {
  EXPECT_EQ(cuv::Options{}.reweighting, Schedule::multiplicative);
  EXPECT_EQ(cuv::Options{}.flip_weight_increment, 5.0);  // the paper's, for "additive"
  for (Schedule s : {Schedule::additive, Schedule::multiplicative, Schedule::neighbourhood}) {
    Schedule back = Schedule::additive;
    EXPECT_TRUE(cuv::parse_reweighting(cuv::reweighting_name(s), back));
    EXPECT_EQ(back, s);
  }
  Schedule unchanged = Schedule::multiplicative;
  EXPECT_FALSE(cuv::parse_reweighting("neighborhood", unchanged));
  EXPECT_EQ(unchanged, Schedule::multiplicative);
}

// Doubling the flipped faces' weights per iteration (the default) reaches a
// flip-free result in fewer solves than the paper's +5: with the iterations
// the default needed, +5 still leaves flips and needs many more to reach 0.
// Flips counted from the UVs' signed areas.
TEST(Injectivity, DefaultNeedsFewerIterationsThanAdditive) {
  const cuv::MeshInput in = sphere_with_hole(14, 28, 0.25);
  const cuv::Options plain = step2_once();
  ASSERT_GT(count_flipped(cuv::unwrap(in, plain)), 50);

  cuv::Options growth;
  growth.refine = false;
  const cuv::Result g = cuv::unwrap(in, growth);
  ASSERT_EQ(count_flipped(g), 0);
  EXPECT_GT(g.iterations, 0);
  EXPECT_LE(g.iterations, 4);

  cuv::Options additive = growth;
  additive.reweighting = Schedule::additive;
  additive.max_iterations = g.iterations;
  EXPECT_GT(count_flipped(cuv::unwrap(in, additive)), 0);

  additive.max_iterations = 40;
  const cuv::Result a = cuv::unwrap(in, additive);
  EXPECT_EQ(count_flipped(a), 0);
  EXPECT_GT(a.iterations, 3 * g.iterations);

  cuv::Options neighbourhood = growth;  // also faster than +5 here
  neighbourhood.reweighting = Schedule::neighbourhood;
  const cuv::Result n = cuv::unwrap(in, neighbourhood);
  EXPECT_EQ(count_flipped(n), 0);
  EXPECT_LT(n.iterations, a.iterations);
  for (const cuv::Result* r : {&g, &a, &n}) {
    EXPECT_LT(max_corner_gap(in, *r, false), 1e-12);
    EXPECT_TRUE(r->uv.allFinite());
  }
}

// Where re-weighting stalls (a nearly closed sphere), it runs to the limit
// when it is all there is, and stops once the flip count stalls when the
// local repair follows; the result is then flip-free all the same.
TEST(Injectivity, StopsEarlyWhereTheRepairFollows) {
  const cuv::MeshInput in = sphere_with_hole(16, 32, 0.08);
  const cuv::Result alone = cuv::unwrap(in, reweighting_only());
  ASSERT_GT(count_flipped(alone), 0);
  EXPECT_EQ(alone.iterations, reweighting_only().max_iterations);

  const cuv::Result repaired = cuv::unwrap(in);
  EXPECT_LT(repaired.iterations, alone.iterations);
  EXPECT_GE(repaired.iterations, static_cast<int>(cuv::kStallIterationsWithoutRows));
  EXPECT_EQ(count_flipped(repaired), 0);
  EXPECT_LT(max_corner_gap(in, repaired, false), 1e-12);
}

// A line from a small hole outwards, on a cap that flips around the hole:
// re-weighting needs several solves under the line's rows.
cuv::MeshInput cap_with_line(std::vector<int>* chain) {
  cuv::MeshInput in = sphere_with_hole(16, 32, 0.2);
  cuv::Constraint line;
  line.type = cuv::ConstraintType::Line;
  for (int r = 0; r < 8; ++r) line.vertices.push_back(r * 32 + 7);
  in.constraints = {line};
  *chain = line.vertices;
  return in;
}

// Intermediate re-weighting solves stop the multiplier iterations early
// (stitch.h, drafts); the result must still meet the rows to round-off.
TEST(Injectivity, ConstrainedReweightingEndsWithTheLineExact) {
  std::vector<int> chain;
  const cuv::MeshInput in = cap_with_line(&chain);
  const cuv::Result r = cuv::unwrap(in, reweighting_only());
  ASSERT_GT(r.iterations, 1);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(line_residual(vertex_uv(in, r), chain), 1e-12);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
}

// Re-weighting leaves up to 1% of the faces (kFewFlips) to the repair, with
// constraint rows too: fewer iterations than re-weighting alone
// needs, and the result is flip-free with the line exact all the same.
TEST(Injectivity, WithRowsStopsSoonerAndTheRepairKeepsTheLine) {
  std::vector<int> chain;
  const cuv::MeshInput in = cap_with_line(&chain);
  const cuv::Result alone = cuv::unwrap(in, reweighting_only());
  const cuv::Result repaired = cuv::unwrap(in);
  EXPECT_LT(repaired.iterations, alone.iterations);
  EXPECT_EQ(count_flipped(repaired), 0);
  EXPECT_LT(line_residual(vertex_uv(in, repaired), chain), 1e-9);
  EXPECT_LT(max_corner_gap(in, repaired, false), 1e-12);
}

// The cap after step 1, its line's vertices as island vertices.
SteppedIsland stepped_cap(std::vector<int>& chain) {
  SteppedIsland p = step1(cap_with_line(&chain));
  const std::vector<int>& source = p.islands[0].source_vertex;
  for (int& v : chain)  // input vertex -> island vertex
    v = static_cast<int>(std::find(source.begin(), source.end(), v) - source.begin());
  return p;
}

// A polished draft is the exact solve with the same weights; the draft
// itself misses the line by no more than the draft tolerance.
TEST(Injectivity, PolishedDraftEqualsTheExactSolve) {
  std::vector<int> chain;
  const SteppedIsland p = stepped_cap(chain);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  std::vector<double> w(mesh.n_faces(), 1.0);
  cuv::Stitcher drafted(mesh, frames, p.theta, &p.lowered[0], true);
  const std::vector<double> scales(drafted.scale_unknowns(), 1.0);
  const cuv::StitchResult first = drafted.solve(w, scales);
  for (auto f : mesh.faces()) {  // raise the weights of the flipped faces, as re-weighting does
    auto fv = mesh.cfv_iter(f);
    const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
    const Eigen::Vector2d e1 = first.uv.row(b) - first.uv.row(a), e2 = first.uv.row(c) - first.uv.row(a);
    if (!(e1.x() * e2.y() - e1.y() * e2.x() > 0)) w[f.idx()] = 4.0;
  }
  ASSERT_NE(std::count(w.begin(), w.end(), 4.0), 0);

  const cuv::StitchResult draft = drafted.solve(w, scales, cuv::Stitcher::Accuracy::draft);
  EXPECT_TRUE(drafted.needs_polish());
  const double draft_miss = line_residual(draft.uv, chain);
  EXPECT_LT(draft_miss, 10 * cuv::kDraftTolerance);
  const cuv::StitchResult polished = drafted.polish();
  EXPECT_FALSE(drafted.needs_polish());

  cuv::Stitcher exact(mesh, frames, p.theta, &p.lowered[0], true);
  exact.solve(std::vector<double>(mesh.n_faces(), 1.0), scales);
  const cuv::StitchResult reference = exact.solve(w, scales);
  EXPECT_LT(line_residual(polished.uv, chain), 1e-12);
  EXPECT_LT((polished.uv - reference.uv).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(line_residual(polished.uv, chain), draft_miss);
}

// Re-weighting stopped at a higher flip count and resumed (Reweighting::run,
// as solve_island does when the early local repair fails) ends where one
// run to the lower count ends: the same iterations, flips and, both
// polished, the same map to round-off.
TEST(Injectivity, ResumedReweightingEndsWhereOneRunEnds) {
  std::vector<int> chain;
  const SteppedIsland p = stepped_cap(chain);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const cuv::Options options;
  const double faces = static_cast<double>(mesh.n_faces());
  cuv::Stitcher one(mesh, frames, p.theta, &p.lowered[0], true);
  const cuv::InjectivityOutcome direct = cuv::Reweighting(one, mesh, options).run(0.0);
  ASSERT_GT(direct.iterations, 2);

  cuv::Options one_iteration = options;  // the count after the first re-weighting solve
  one_iteration.max_iterations = 1;
  cuv::Stitcher probe(mesh, frames, p.theta, &p.lowered[0], true);
  const size_t after_one = cuv::Reweighting(probe, mesh, one_iteration).run(0.0).flipped.size();
  ASSERT_GT(after_one, 0u);

  cuv::Stitcher two(mesh, frames, p.theta, &p.lowered[0], true);
  cuv::Reweighting resumable(two, mesh, options);
  const int stopped = resumable.run((static_cast<double>(after_one) + 0.5) / faces).iterations;
  ASSERT_LE(stopped, 1);
  const cuv::InjectivityOutcome resumed = resumable.run(0.0);
  EXPECT_EQ(resumed.iterations, direct.iterations);
  EXPECT_EQ(resumed.flipped, direct.flipped);
  EXPECT_LT((resumed.uv - direct.uv).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(line_residual(resumed.uv, chain), 1e-12);
}

// Step 2 with rows analysed ahead (stitch_ahead.h): made with placeholder
// rotations, then given step 1's, it solves as a Stitcher made with them.
TEST(Injectivity, StitcherAnalysedAheadSolvesAsOneMadeAfterStep1) {
  std::vector<int> chain;
  const SteppedIsland p = stepped_cap(chain);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  cuv::Stitcher ahead(mesh, frames, std::vector<double>(mesh.n_faces(), 0.0), &p.lowered[0], true);
  ahead.analyse_ahead();
  ASSERT_TRUE(ahead.set_rotations(p.theta));
  cuv::Stitcher after(mesh, frames, p.theta, &p.lowered[0], true);
  const std::vector<double> w(mesh.n_faces(), 1.0), scales(after.scale_unknowns(), 1.0);
  const cuv::StitchResult a = ahead.solve(w, scales), b = after.solve(w, scales);
  EXPECT_LT((a.uv - b.uv).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(line_residual(a.uv, chain), 1e-12);
}

}  // namespace
}  // namespace cuv_test
