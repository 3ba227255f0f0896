// Step 1's conflict diagnosis checks the constraints' rows on the faces'
// turns (rotation_conflicts.h): a few terms per row where the island's own
// rows take a QR of the whole island per check, and the same groups.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "constraint_fixtures.h"
#include "cuv/islands.h"
#include "cuv/lower_constraints.h"
#include "cuv/rotation_conflicts.h"
#include "cuv/rotations.h"
#include "cuv/solve_island.h"
#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

// Island 0 of `in`, its constraints lowered.
struct Lowered {
  std::vector<cuv::Island> islands;
  std::vector<cuv::PreparedIsland> prepared;
  std::vector<cuv::IslandConstraints> constraints;
  cuv::RotationSystem system() const {
    return cuv::build_rotation_system(islands[0].mesh, prepared[0].frames, prepared[0].topology, &constraints[0]);
  }
};

Lowered lowered(const cuv::MeshInput& in) {
  Lowered out;
  out.islands = cuv::cut_along_seams(in);
  for (auto& island : out.islands) out.prepared.push_back(cuv::prepare_island(island));
  out.constraints = cuv::lower_constraints(in, out.islands, out.prepared);
  return out;
}

// The groups from the island's own rows: the diagnosis without the mesh.
std::vector<std::vector<int>> groups_from_the_island_rows(cuv::RotationSystem sys) {
  sys.mesh = nullptr;
  EXPECT_FALSE(cuv::constraint_rows_on_turns(sys, "test"));
  return cuv::conflicting_constraints(sys, "test");
}

TEST(RotationConflicts, APathsRowIsTheDifferenceOfTheTurnsAtItsEnds) {
  constexpr int n = 16;
  auto at = [](int s, int r) { return grid_vertex(n, s, r); };
  cuv::MeshInput in = bumpy_grid(n);
  in.constraints = conflicting_angles(at(2, 2), at(3, 2), at(8, 2), at(8, 3), at(4, 6), at(5, 7));
  in.constraints.push_back(line(grid_row(n, 12, 2, 13)));
  const Lowered l = lowered(in);
  const cuv::RotationSystem sys = l.system();
  const auto on_turns = cuv::constraint_rows_on_turns(sys, "test");
  ASSERT_TRUE(on_turns);
  int constraint_rows = 0;
  for (int owner : sys.row_owner) constraint_rows += owner >= 0;
  ASSERT_EQ(on_turns->A.rows(), constraint_rows);
  for (Eigen::Index r = 0; r < on_turns->A.rows(); ++r) {
    const Eigen::SparseVector<double> row = on_turns->A.row(r);
    EXPECT_LE(row.nonZeros(), 2) << "row " << r;
    EXPECT_NEAR(row.sum(), 0.0, 1e-12) << "row " << r;  // +1 at one end, -1 at the other
  }
  // The island's rows (the angle 45 included) miss; on the turns, too.
  EXPECT_EQ(cuv::conflicting_constraints(sys, "test"), (std::vector<std::vector<int>>{{0, 1, 2}}));
}

TEST(RotationConflicts, TheTurnsGiveTheGroupsThatTheIslandsRowsGive) {
  constexpr int n = 16;
  auto at = [](int s, int r) { return grid_vertex(n, s, r); };
  cuv::MeshInput in = bumpy_grid(n);
  in.constraints = {line(grid_row(n, 1, 1, 6))};  // holds
  for (const cuv::Constraint& c : conflicting_angles(at(2, 3), at(3, 3), at(8, 3), at(8, 4), at(4, 7), at(5, 8)))
    in.constraints.push_back(c);
  in.constraints.push_back(line(grid_column(n, 12, 2, 9)));  // holds
  for (const cuv::Constraint& c : conflicting_angles(at(3, 10), at(4, 10), at(9, 10), at(9, 11), at(5, 13), at(6, 14)))
    in.constraints.push_back(c);
  const Lowered l = lowered(in);  // (sys.mesh points into it)
  const cuv::RotationSystem sys = l.system();
  ASSERT_TRUE(cuv::constraint_rows_on_turns(sys, "test"));
  const auto groups = cuv::conflicting_constraints(sys, "test");
  EXPECT_EQ(groups, (std::vector<std::vector<int>>{{1, 2, 3}, {5, 6, 7}}));
  EXPECT_EQ(groups, groups_from_the_island_rows(sys));
}

// A circle around a hole takes the hole's row (its own rows imply it).
// Without the circle the hole's row holds again: the groups are what the
// solve without their culprits finds, and that solve holds. (The check
// without the row let the hole turn freely, named the circle with the
// trio, and the solve without the trio's culprit failed again; on lion,
// with its sharp edges as seams and its lines along U / V, the add-on ran
// ten times, one circle fewer each time.)
TEST(RotationConflicts, WithoutTheCircleThatTookItsRowAHoleKeepsThatRow) {
  constexpr int sectors = 24;
  cuv::MeshInput in = spherical_band(5, sectors);
  for (int i = 0; i < in.vertices.rows(); ++i) in.vertices.row(i) *= 1 + 0.05 * std::sin(7.0 * i);
  std::vector<int> hole;
  for (int s = 0; s < sectors; ++s) hole.push_back(s);
  auto at = [](int ring, int s) { return ring * sectors + s; };
  in.constraints = {circle(hole)};
  for (const cuv::Constraint& c : conflicting_angles(at(2, 0), at(2, 1), at(2, 8), at(3, 8), at(3, 14), at(3, 15)))
    in.constraints.push_back(c);
  // an angle between two rim edges that the circle turns by 180 degrees
  in.constraints.push_back(angle(at(0, 0), at(0, 1), at(0, 12), at(0, 13), 90));
  const Lowered l = lowered(in);
  const cuv::RotationSystem sys = l.system();
  ASSERT_EQ(sys.replaced_holes.rows(), 1);
  ASSERT_TRUE(cuv::constraint_rows_on_turns(sys, "test"));
  const auto groups = cuv::conflicting_constraints(sys, "test");
  EXPECT_EQ(groups, (std::vector<std::vector<int>>{{1, 2, 3}, {0, 4}}));
  EXPECT_EQ(groups, groups_from_the_island_rows(sys));

  in.constraints.erase(in.constraints.begin() + 3, in.constraints.end());  // the culprits 3 and 4 left out
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(circle_residual(vertex_uv(in, r), hole), 1e-9);
}

}  // namespace
}  // namespace cuv_test
