// Re-weighting (paper §4.2) removes the flips a plain step 2 leaves.
#include <gtest/gtest.h>

#include "cuv/injectivity.h"
#include "geometry_checks.h"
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

TEST(Injectivity, SphereWithSmallHoleFlipsWithoutReweightingAndNotWith) {
  const cuv::MeshInput in = sphere_with_hole(12, 24, 0.3);
  const cuv::Options plain = step2_once();
  EXPECT_GT(count_flipped(cuv::unwrap(in, plain)), 0);

  // up to 40 iterations, no refinement stage: the default schedule and the paper's +5
  for (Schedule schedule : {cuv::Options{}.reweighting, Schedule::additive}) {
    cuv::Options reweighting_only;
    reweighting_only.refine = false;
    reweighting_only.reweighting = schedule;
    const cuv::Result r = cuv::unwrap(in, reweighting_only);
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
  cuv::Options reweighting_only;
  reweighting_only.refine = false;
  const cuv::Result alone = cuv::unwrap(in, reweighting_only);
  ASSERT_GT(count_flipped(alone), 0);
  EXPECT_EQ(alone.iterations, reweighting_only.max_iterations);

  const cuv::Result repaired = cuv::unwrap(in);
  EXPECT_LT(repaired.iterations, alone.iterations);
  EXPECT_GE(repaired.iterations, static_cast<int>(cuv::kStallIterations));
  EXPECT_EQ(count_flipped(repaired), 0);
  EXPECT_LT(max_corner_gap(in, repaired, false), 1e-12);
}

}  // namespace
}  // namespace cuv_test
