// Re-weighting (paper §4.2) removes the flips a plain step 2 leaves.
#include <gtest/gtest.h>

#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

TEST(Injectivity, SphereWithSmallHoleFlipsWithoutReweightingAndNotWith) {
  const cuv::MeshInput in = sphere_with_hole(12, 24, 0.3);
  cuv::Options plain;
  plain.max_iterations = 0;
  plain.refine = false;
  EXPECT_GT(count_flipped(cuv::unwrap(in, plain)), 0);

  cuv::Options reweighting_only;  // up to 40 iterations, no refinement stage
  reweighting_only.refine = false;
  const cuv::Result r = cuv::unwrap(in, reweighting_only);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
  EXPECT_TRUE(r.uv.allFinite());
}

}  // namespace
}  // namespace cuv_test
