// One failed solve names every fault it found (InputError::also): other
// islands', other constraints', further conflicts. The add-on leaves the
// sharp-edge default's constraints at fault free and solves again, once
// for all of them rather than once each.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "constraint_fixtures.h"
#include "cuv/errors.h"
#include "cuv/row_conflicts.h"
#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

constexpr int N = 16;
int vid(int s, int r) { return grid_vertex(N, s, r); }

cuv::MeshInput bumpy_grid() { return cuv_test::bumpy_grid(N); }

// Three angles between a row edge, a column edge and a diagonal edge that
// cannot all hold (90 + 90 is not 45), `s` and `r` steps up the grid.
std::vector<cuv::Constraint> conflicting_angles(int s, int r) {
  return cuv_test::conflicting_angles(vid(2 + s, 2 + r), vid(3 + s, 2 + r), vid(8 + s, 2 + r), vid(8 + s, 3 + r),
                                      vid(4 + s, 6 + r), vid(5 + s, 7 + r));
}

cuv::InputError thrown(const cuv::MeshInput& in) {
  try {
    cuv::unwrap(in);
  } catch (const cuv::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return cuv::InputError("");
}

TEST(FaultsTogether, IndependentAngleConflictsInOneIslandAreNamedAtOnce) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = conflicting_angles(0, 0);
  for (const cuv::Constraint& c : conflicting_angles(1, 7)) in.constraints.push_back(c);
  const cuv::InputError e = thrown(in);
  EXPECT_EQ(std::string(e.what()), "constraints 0, 1, 2 conflict: their angles cannot all hold together");
  ASSERT_EQ(e.also.size(), 1u);
  EXPECT_EQ(e.also[0], "constraints 3, 4, 5 conflict: their angles cannot all hold together");
}

TEST(FaultsTogether, AtMostSixteenConflictsOfAnIslandPerSolve) {
  // 30 independent trios on a larger grid: each conflict's search costs
  // solves of the island's rows, so one failed solve names the first 16
  constexpr int n = 40;
  auto at = [](int s, int r) { return grid_vertex(n, s, r); };
  cuv::MeshInput in = grid(n);
  for (int s = 0; s <= 28; s += 7)
    for (int r = 0; r <= 30; r += 6)
      for (const cuv::Constraint& k : cuv_test::conflicting_angles(at(2 + s, 2 + r), at(3 + s, 2 + r), at(8 + s, 2 + r),
                                                                   at(8 + s, 3 + r), at(4 + s, 6 + r), at(5 + s, 7 + r)))
        in.constraints.push_back(k);
  ASSERT_EQ(in.constraints.size(), 90u);
  const cuv::InputError e = thrown(in);
  EXPECT_EQ(std::string(e.what()), "constraints 0, 1, 2 conflict: their angles cannot all hold together");
  ASSERT_EQ(e.also.size(), 15u);
  EXPECT_EQ(e.also.back(), "constraints 45, 46, 47 conflict: their angles cannot all hold together");
}

TEST(FaultsTogether, EveryIslandsFaultComesWithTheFirst) {
  // two copies of the grid side by side: two islands, a conflict in each
  cuv::MeshInput one = bumpy_grid();
  one.constraints = conflicting_angles(0, 0);
  const cuv::InputError e = thrown(side_by_side(one, one));
  EXPECT_EQ(std::string(e.what()), "constraints 0, 1, 2 conflict: their angles cannot all hold together");
  ASSERT_EQ(e.also.size(), 1u);
  EXPECT_EQ(e.also[0], "constraints 3, 4, 5 conflict: their angles cannot all hold together");
}

// Once an island has failed the unwrap returns no map, so the others skip
// what only mends theirs (solve_island.cpp); their own faults are still
// found. One thread: the larger island, with its conflict in step 1, is
// solved first; then the smaller one, whose pins pull its two lines apart,
// is refused in step 2.
TEST(FaultsTogether, AnIslandSolvedAfterAnotherFailedStillNamesItsStepTwoFaults) {
  constexpr int g = 12;
  cuv::MeshInput second = grid(g);
  const std::vector<int> across = grid_row(g, g / 2, 2, g - 2), up = grid_column(g, g / 2, g / 2 + 2, g - 2);
  second.constraints = {line(across), line(up), pin(across.front(), 0.125, 0.5), pin(across.back(), 0.875, 0.5),
                        pin(up.front(), 0.5, 0.625), pin(up.back(), 0.6, 0.875)};
  const std::string alone = thrown(second).what();
  ASSERT_NE(alone.find("cannot all hold in the plane with the pins (constraints 2, 3, 4, 5)"), std::string::npos) << alone;

  cuv::MeshInput first = bumpy_grid();
  first.constraints = conflicting_angles(0, 0);
  const cuv::MeshInput in = side_by_side(first, second);
  cuv::Options one_thread;
  one_thread.threads = 1;
  try {
    cuv::unwrap(in, one_thread);
    ADD_FAILURE() << "no InputError";
  } catch (const cuv::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "constraints 0, 1, 2 conflict: their angles cannot all hold together");
    ASSERT_EQ(e.also.size(), 1u);
    // the same fault, its constraints numbered 3 on
    std::string renumbered = alone;
    for (const auto& [from, to] : {std::pair{"constraints 1 ", "constraints 4 "}, {"2, 3, 4, 5", "5, 6, 7, 8"}})
      if (renumbered.find(from) != std::string::npos) renumbered.replace(renumbered.find(from), std::string(from).size(), to);
    EXPECT_EQ(e.also[0], renumbered);
  }
}

TEST(FaultsTogether, EveryConstraintThatCannotBeLoweredIsNamed) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = {circle(grid_row(N, 4, 2, 8)), line(grid_row(N, 6, 2, 8)), circle(grid_row(N, 10, 2, 8))};
  const cuv::InputError e = thrown(in);
  EXPECT_EQ(std::string(e.what()).rfind("constraint 0 (circle): vertices ", 0), 0u) << e.what();
  ASSERT_EQ(e.also.size(), 1u);
  EXPECT_EQ(e.also[0].rfind("constraint 2 (circle): vertices ", 0), 0u) << e.also[0];
}

// Six lines that end at one vertex, along its row, its column and its
// diagonal: every edge there has its rotation fixed, so the faces around
// it keep their 3D angles, and those only close up in the plane if they
// sum to 360 degrees.
std::vector<cuv::Constraint> star_of_lines(int s, int r) {
  std::vector<int> down_left, up_right;
  for (int k = 3; k >= 0; --k) down_left.push_back(vid(s - k, r - k));
  for (int k = 0; k <= 3; ++k) up_right.push_back(vid(s + k, r + k));
  return {line(grid_row(N, r, s - 3, s)), line(grid_row(N, r, s, s + 3)), line(grid_column(N, s, r - 3, r)),
          line(grid_column(N, s, r, r + 3)), line(down_left), line(up_right)};
}

TEST(FaultsTogether, AVertexWhoseEveryEdgeIsFixedNamesTheLinesThere) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = star_of_lines(7, 8);  // on the bump's slope: its angles do not sum to 360
  const cuv::InputError e = thrown(in);
  EXPECT_EQ(std::string(e.what()).rfind("constraints 0, 1, 2, 3, 4, 5: every edge at vertex " + std::to_string(vid(7, 8)) +
                                            " lies on one of them, so the angles around it cannot change: they sum to ",
                                        0),
            0u)
      << e.what();
  // one of them left free, the others hold
  in.constraints.pop_back();
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  for (const cuv::Constraint& c : in.constraints) EXPECT_LT(line_residual(uv, c.vertices), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(FaultsTogether, AFlatVertexWhoseEveryEdgeIsFixedHolds) {
  cuv::MeshInput in = grid(N);  // flat: the angles at every inner vertex sum to 360
  in.constraints = star_of_lines(7, 8);
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  for (const cuv::Constraint& c : in.constraints) EXPECT_LT(line_residual(uv, c.vertices), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

// Rows over [u of 3 free vertices, v of them, 2 scales]: rows 0-1 join
// vertices 0 and 1 (owner 4 and 7), row 2 vertex 2 and scale 1 (owner 5),
// row 3 scale 0 and vertex 1 (owner 9).
TEST(FaultsTogether, MissedRowsSplitWhereTheyShareNoUnknown) {
  Eigen::SparseMatrix<double> C(4, 8);
  C.insert(0, 0) = 1, C.insert(0, 1) = -1;  // u0 - u1
  C.insert(1, 4) = 1;                       // v1
  C.insert(2, 5) = 1, C.insert(2, 7) = -1;  // v2 - scale 1
  C.insert(3, 6) = 1, C.insert(3, 1) = 1;   // scale 0 + u1
  C.makeCompressed();
  const std::vector<int> owner = {4, 7, 5, 9};
  Eigen::VectorXd r(4);
  r << 0.5, 1e-9, 0.25, 0.125;
  const std::vector<cuv::MissedRows> groups = cuv::missed_row_groups(C, r, 1e-6, owner, 3);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].owners, (std::vector<int>{4, 9}));  // row 1 (owner 7) does not miss
  EXPECT_EQ(groups[0].worst, 0.5);
  EXPECT_EQ(groups[1].owners, (std::vector<int>{5}));
  EXPECT_EQ(groups[1].worst, 0.25);
}

}  // namespace
}  // namespace cuv_test
