// Each constraint type on synthetic meshes, measured from the UVs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "constraint_fixtures.h"
#include "cuv/errors.h"
#include "geometry_checks.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace cuv_test {
namespace {

constexpr int N = 16;
int vid(int s, int r) { return grid_vertex(N, s, r); }

cuv::MeshInput bumpy_grid() { return cuv_test::bumpy_grid(N); }

std::vector<int> row_chain(int r, int s0, int s1) { return grid_row(N, r, s0, s1); }
std::vector<int> hexagon(int s0, int r0, int k) { return grid_hexagon(N, s0, r0, k); }

std::string error_of(const cuv::MeshInput& in) { return unwrap_error(in); }

TEST(Constraints, LineAcrossTheBumpIsStraight) {
  cuv::MeshInput in = bumpy_grid();
  const auto chain = row_chain(N / 2, 1, N - 1);
  ASSERT_GT(line_residual(vertex_uv(in, cuv::unwrap(in)), chain), 1e-3);  // bent without it
  in.constraints = {line(chain)};
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(line_residual(vertex_uv(in, r), chain), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
}

TEST(Constraints, AxisLinesPointAlongUAndV) {
  cuv::MeshInput in = bumpy_grid();
  const auto across = row_chain(N / 2, 1, N - 1);
  std::vector<int> up;
  for (int r = 2; r <= N - 2; ++r) up.push_back(vid(3, r));
  in.constraints = {line(across, 'u'), line(up, 'v')};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(line_residual(uv, across), 1e-9);
  EXPECT_LT(line_residual(uv, up), 1e-9);
  const Eigen::Vector2d du = uv.row(across.back()) - uv.row(across.front());
  const Eigen::Vector2d dv = uv.row(up.back()) - uv.row(up.front());
  EXPECT_LT(std::abs(du.y()) / du.norm(), 1e-9);
  EXPECT_LT(std::abs(dv.x()) / dv.norm(), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

cuv::Constraint sensed(cuv::Constraint c, int sense) {
  c.sense = sense;
  return c;
}

// UV direction of a chain, first vertex to last.
Eigen::Vector2d chord(const Eigen::MatrixXd& uv, const std::vector<int>& chain) {
  return (uv.row(chain.back()) - uv.row(chain.front())).transpose().normalized();
}

TEST(Constraints, AnAxisLineWithASenseRunsThatWayAlongTheAxis) {
  cuv::MeshInput in = bumpy_grid();
  const auto across = row_chain(N / 2, 1, N - 1);
  for (int sense : {1, -1}) {
    in.constraints = {sensed(line(across, 'u'), sense)};
    const cuv::Result r = cuv::unwrap(in);
    const Eigen::MatrixXd uv = vertex_uv(in, r);
    EXPECT_LT((chord(uv, across) - Eigen::Vector2d(sense, 0)).norm(), 1e-9) << sense;
    EXPECT_LT(line_residual(uv, across), 1e-9) << sense;
    EXPECT_EQ(count_flipped(r), 0) << sense;
    EXPECT_LT(r.constraints.at(0).residual, 1e-9) << sense;
  }
}

// Length of a chain in 3D (uv: nullptr) or in UV.
double chain_length(const cuv::MeshInput& in, const std::vector<int>& chain, const Eigen::MatrixXd* uv = nullptr) {
  double l = 0;
  for (size_t k = 1; k < chain.size(); ++k)
    l += uv ? (uv->row(chain[k]) - uv->row(chain[k - 1])).norm()
            : (in.vertices.row(chain[k]) - in.vertices.row(chain[k - 1])).norm();
  return l;
}

// A second line along u whose first edge comes down and back (253 degrees
// off the first line: its first vertex moved right) before the rest runs
// parallel to it. Modulo pi, the nearest turn of that first edge
// onto the axis is the wrong way: the line is laid back along the first,
// and the faces between them are squeezed to keep from flipping (both
// lines at half their length). The senses say which way each runs.
TEST(Constraints, SensesKeepTwoParallelLinesRunningTheSameWay) {
  cuv::MeshInput in = grid(N);
  const auto below = row_chain(2, 1, N - 1);
  std::vector<int> above = {vid(3, 9)};
  in.vertices(vid(3, 9), 0) += 0.3 / N;
  for (int s = 3; s <= N - 2; ++s) above.push_back(vid(s, 8));
  in.constraints = {line(below, 'u'), line(above, 'u')};
  const Eigen::MatrixXd modulo_pi = vertex_uv(in, cuv::unwrap(in));
  ASSERT_LT(chord(modulo_pi, below).dot(chord(modulo_pi, above)), 0);  // laid back along it without senses
  in.constraints = {sensed(line(below, 'u'), 1), sensed(line(above, 'u'), 1)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT((chord(uv, below) - Eigen::Vector2d(1, 0)).norm(), 1e-9);
  EXPECT_LT((chord(uv, above) - Eigen::Vector2d(1, 0)).norm(), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
  for (const auto& chain : {below, above}) EXPECT_GT(chain_length(in, chain, &uv) / chain_length(in, chain), 0.8);
}

TEST(Constraints, HexagonLoopBecomesACircle) {
  cuv::MeshInput in = bumpy_grid();
  const auto loop = hexagon(5, 5, 3);  // around the bump's top
  ASSERT_GT(circle_residual(vertex_uv(in, cuv::unwrap(in)), loop), 1e-3);
  in.constraints = {circle(loop)};
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(circle_residual(vertex_uv(in, r), loop), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

// Where the user's loop starts is no part of the constraint: its closing
// edge has no row of its own (it would be dependent), but its length
// still counts in the scale's stiffness. Without it, each start held the
// scale a little differently: the map moved by up to 4e-5 here.
TEST(Constraints, CircleMapDoesNotDependOnWhereTheLoopStarts) {
  cuv::MeshInput in = bumpy_grid();
  const auto loop = hexagon(5, 5, 3);
  in.constraints = {circle(loop)};
  const Eigen::MatrixXd first = vertex_uv(in, cuv::unwrap(in));
  for (size_t start : {size_t(1), loop.size() / 2, loop.size() - 1}) {
    std::vector<int> turned(loop.begin() + start, loop.end());
    turned.insert(turned.end(), loop.begin(), loop.begin() + start);
    in.constraints = {circle(turned)};
    const cuv::Result r = cuv::unwrap(in);
    const Eigen::MatrixXd uv = vertex_uv(in, r);
    EXPECT_LT(circle_residual(uv, turned), 1e-9);
    EXPECT_LT((uv - first).cwiseAbs().maxCoeff(), 1e-9 * first.cwiseAbs().maxCoeff()) << "start " << start;
  }
}

TEST(Constraints, CircleOnAHoleAndOnTheOuterBoundary) {
  cuv::MeshInput in = spherical_band(5, 24);
  // perturb the rings so that nothing is round by symmetry
  for (int i = 0; i < in.vertices.rows(); ++i) in.vertices.row(i) *= 1 + 0.05 * std::sin(7.0 * i);
  std::vector<int> inner, outer;
  for (int s = 0; s < 24; ++s) inner.push_back(s);
  for (int s = 23; s >= 0; --s) outer.push_back(5 * 24 + s);
  in.constraints = {circle(inner), circle(outer)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(circle_residual(uv, inner), 1e-9);
  EXPECT_LT(circle_residual(uv, outer), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

// A hole's rim whose cap is a fan of triangles from rim vertex 0 (a CAD
// disk, rounded): rim vertices 1 and n - 1 hold the circle's two edges in
// a single triangle, whose angle no rotation can change, and the rim's
// noise leaves it off the evenly spaced circle's. The circle is spaced
// anew there instead of refused.
cuv::MeshInput fan_capped_disk(int n, double noise) {
  cuv::MeshInput in;
  in.vertices.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n, r = 1 + noise * std::sin(5.0 * i);
    in.vertices.row(i) << r * std::cos(t), r * std::sin(t), 0.1 * std::cos(3 * t);
    in.vertices.row(n + i) << 1.6 * std::cos(t), 1.6 * std::sin(t), 0.2 * std::sin(2 * t);
  }
  std::vector<std::array<int, 3>> T;
  for (int k = 1; k + 1 < n; ++k) T.push_back({0, k, k + 1});
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    T.push_back({i, n + i, n + j});
    T.push_back({i, n + j, j});
  }
  in.triangles.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f) in.triangles.row(static_cast<Eigen::Index>(f)) << T[f][0], T[f][1], T[f][2];
  return in;
}

TEST(Constraints, ACircleThroughSingleTrianglesIsSpacedAnewAndHolds) {
  const int n = 20;
  cuv::MeshInput in = fan_capped_disk(n, 0.03);
  std::vector<int> rim(n);
  for (int i = 0; i < n; ++i) rim[i] = i;
  in.constraints = {circle(rim)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(circle_residual(uv, rim), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
  // the single triangles' UV angles at vertices 1 and n - 1 are their 3D ones
  for (auto [a, v, b] : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{n - 2, n - 1, 0}}) {
    auto angle = [&](auto p, auto q, auto o) { return std::acos((p - o).normalized().dot((q - o).normalized())); };
    const Eigen::Vector3d A = in.vertices.row(a), V = in.vertices.row(v), B = in.vertices.row(b);
    const Eigen::Vector2d a2 = uv.row(a), v2 = uv.row(v), b2 = uv.row(b);
    EXPECT_NEAR(angle(a2, b2, v2), angle(A, B, V), 1e-9) << "vertex " << v;
  }
}

TEST(ConstraintErrors, ACircleWithSharpCornersIsRefused) {
  // a lattice triangle's boundary: the inside of each corner is a single
  // triangle (45, 90 and 45 degrees), which would need the arcs beside the
  // three corners to span 270, 180 and 270 degrees of the circle's 360
  cuv::MeshInput in = bumpy_grid();
  std::vector<int> loop = grid_row(N, 4, 4, 10);                 // (4,4) .. (10,4)
  for (int k = 1; k <= 6; ++k) loop.push_back(vid(10, 4 + k));  // up the column to (10,10)
  for (int k = 5; k >= 1; --k) loop.push_back(vid(4 + k, 4 + k));  // down the diagonal
  in.constraints = {circle(loop)};
  EXPECT_NE(error_of(in).find("constraint 0 (circle): the angle at vertex"), std::string::npos) << error_of(in);
  EXPECT_NE(error_of(in).find("(inside the single triangle"), std::string::npos) << error_of(in);
}

TEST(Constraints, AngleBetweenSeparateEdges) {
  cuv::MeshInput in = bumpy_grid();
  const int a = vid(2, 2), b = vid(3, 2), c = vid(12, 10), d = vid(12, 11);
  for (double degrees : {90.0, 45.0, -120.0}) {
    in.constraints = {angle(a, b, c, d, degrees)};
    const cuv::Result r = cuv::unwrap(in);
    const double measured = uv_angle(vertex_uv(in, r), a, b, c, d);
    EXPECT_LT(std::abs(std::remainder(measured - degrees * M_PI / 180, 2 * M_PI)), 1e-9) << degrees;
    EXPECT_EQ(count_flipped(r), 0);
  }
}

TEST(Constraints, AngleBetweenAdjacentEdges) {
  cuv::MeshInput in = bumpy_grid();
  const int v = vid(8, 6);
  in.constraints = {angle(v, vid(9, 6), v, vid(8, 7), 100.0)};  // 90 degrees in 3D
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(std::abs(uv_angle(vertex_uv(in, r), v, vid(9, 6), v, vid(8, 7)) - 100 * M_PI / 180), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Constraints, ShapeKeepsThePlanarProfile) {
  cuv::MeshInput in = bumpy_grid();
  const auto chain = row_chain(N / 2, 0, N);  // the profile through the bump: a planar curve
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Shape;
  c.vertices = chain;
  in.constraints = {c};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  // compare with the 3D profile (x, z) up to a similarity, through edge lengths
  // and turning angles, which a similarity keeps
  double scale = (uv.row(chain[1]) - uv.row(chain[0])).norm() /
                 (in.vertices.row(chain[1]) - in.vertices.row(chain[0])).norm();
  for (size_t k = 1; k < chain.size(); ++k) {
    const double l2 = (uv.row(chain[k]) - uv.row(chain[k - 1])).norm();
    const double l3 = (in.vertices.row(chain[k]) - in.vertices.row(chain[k - 1])).norm();
    EXPECT_NEAR(l2 / l3, scale, 1e-9 * scale);
  }
  for (size_t k = 1; k + 1 < chain.size(); ++k) {
    auto turn2 = uv_angle(uv, chain[k - 1], chain[k], chain[k], chain[k + 1]);
    const Eigen::Vector3d p = in.vertices.row(chain[k - 1]), q = in.vertices.row(chain[k]),
                          s = in.vertices.row(chain[k + 1]);
    const double turn3 = std::atan2((q - p).x() * (s - q).z() - (q - p).z() * (s - q).x(),
                                    (q - p).x() * (s - q).x() + (q - p).z() * (s - q).z());
    EXPECT_NEAR(std::abs(turn2), std::abs(turn3), 1e-9);
  }
  EXPECT_EQ(count_flipped(r), 0);
}

// The outline of a ring under the cap lies in a horizontal plane, and the
// surface along it faces down: the plane's normal follows it down, and the
// outline seen from below turns the other way round the cap from the way the
// cap's map can. Taken so, the rows left 371 of the 1128 faces flipped.
TEST(Constraints, ClosedShapeUnderAnOverhangTurnsWithTheSurface) {
  std::vector<int> ring;
  cuv::MeshInput in = mushroom(24, ring);
  for (bool reversed : {false, true}) {
    std::vector<int> loop = ring;
    if (reversed) std::reverse(loop.begin(), loop.end());
    in.constraints = {closed_shape(loop)};
    const cuv::Result r = cuv::unwrap(in);
    EXPECT_EQ(count_flipped(r), 0) << (reversed ? "reversed" : "");
    EXPECT_LT(shape_residual(in, vertex_uv(in, r), loop), 1e-9);
  }
}

// Round a strip of cells whose sides rise and fall in opposite ways, the
// loop's outline on its best-fit plane (upright, along the strip) is a
// figure of eight: it turns 0 times, where the strip's map turns once. (Two
// corners cut along the cells' diagonals: a corner with one triangle inside
// cannot turn at all.)
TEST(ConstraintErrors, ClosedShapeWhoseOutlineCrossesItself) {
  const double x0 = 2.0 / N, x1 = 13.0 / N, yc = 8.0 / N;
  cuv::MeshInput in = grid(N, [&](double x, double y) { return 8 * (y - yc) * std::sin(2 * M_PI * (x - x0) / (x1 - x0)); });
  std::vector<int> loop = row_chain(7, 2, 12);
  loop.push_back(vid(13, 8));
  loop.push_back(vid(13, 9));
  for (int s = 12; s >= 3; --s) loop.push_back(vid(s, 9));
  loop.push_back(vid(2, 8));
  in.constraints = {closed_shape(loop)};
  EXPECT_NE(error_of(in).find("constraint 0 (shape): its outline, projected onto its best-fit plane, crosses "
                              "itself (it turns 0 times around the part of the surface it encloses)"),
            std::string::npos)
      << error_of(in);
}

TEST(Constraints, FlatRegionKeepsItsShape) {
  cuv::MeshInput in = bumpy_grid();
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Region;
  for (int r = 0; r < 3; ++r)  // the flat strip along the bottom
    for (int s = 0; s < N; ++s) c.faces.insert(c.faces.end(), {2 * (r * N + s), 2 * (r * N + s) + 1});
  in.constraints = {c};
  const cuv::Result r = cuv::unwrap(in);
  double lo = 1e300, hi = 0;
  for (int f : c.faces)
    for (int k = 0; k < 3; ++k) {
      const double l2 = (corner_uv(r, f, (k + 1) % 3) - corner_uv(r, f, k)).norm();
      const double l3 = (in.vertices.row(in.triangles(f, (k + 1) % 3)) - in.vertices.row(in.triangles(f, k))).norm();
      lo = std::min(lo, l2 / l3);
      hi = std::max(hi, l2 / l3);
    }
  EXPECT_LT(hi / lo - 1, 1e-9);  // one common scale: the region is rigid up to similarity
  EXPECT_EQ(count_flipped(r), 0);
}

TEST(Constraints, PinsAreReproducedExactly) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = {pin(vid(0, 0), 0.1, 0.2), pin(vid(N, N), 0.9, 0.85), pin(vid(N, 0), 0.95, 0.1)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT((uv.row(vid(0, 0)) - Eigen::RowVector2d(0.1, 0.2)).norm(), 1e-12);
  EXPECT_LT((uv.row(vid(N, N)) - Eigen::RowVector2d(0.9, 0.85)).norm(), 1e-12);
  EXPECT_LT((uv.row(vid(N, 0)) - Eigen::RowVector2d(0.95, 0.1)).norm(), 1e-12);
  EXPECT_EQ(count_flipped(r), 0);
}

double uv_area(const cuv::Result& r) {
  double a = 0;
  for (int t = 0; t < r.uv.rows() / 3; ++t) a += signed_area(r, t);
  return a;
}

// Two pins fix the map's scale as well as its turn (method.md): wherever
// they are, the map is the unpinned one moved, turned and scaled, not one
// stretched between them.
TEST(Constraints, TwoPinsScaleAndTurnTheWholeMap) {
  cuv::MeshInput in = bumpy_grid();
  const Eigen::MatrixXd free = vertex_uv(in, cuv::unwrap(in));
  for (const double apart : {0.01, 40.0}) {  // the free map puts the two about 1 apart
    const Eigen::Vector2d a(5, -3), b = a + apart * Eigen::Vector2d(std::cos(2.0), std::sin(2.0));
    in.constraints = {pin(vid(0, 0), a.x(), a.y()), pin(vid(N, 0), b.x(), b.y())};
    const cuv::Result r = cuv::unwrap(in);
    const Eigen::MatrixXd uv = vertex_uv(in, r);
    EXPECT_LT((uv.row(vid(0, 0)).transpose() - a).norm(), 1e-12 * apart) << apart;
    EXPECT_LT((uv.row(vid(N, 0)).transpose() - b).norm(), 1e-12 * apart) << apart;
    EXPECT_EQ(count_flipped(r), 0) << apart;
    EXPECT_LT(similarity_residual(free, uv), 1e-9) << apart;
  }
}

// With an axis fixing the turn (modulo pi), two pins along it still fix
// the scale, and which way the map runs along the axis. With a sense the
// axis fixes the turn outright: the pins fix the scale alone.
TEST(Constraints, PinsAlongAnAxisScaleTheMap) {
  for (int sense : {0, 1}) {
    cuv::MeshInput in = bumpy_grid();
    const auto across = row_chain(N / 2, 1, N - 1);
    in.constraints = {sensed(line(across, 'u'), sense)};
    const cuv::Result unpinned = cuv::unwrap(in);
    const Eigen::MatrixXd free = vertex_uv(in, unpinned);
    const double border = std::abs(free(vid(N, 0), 0) - free(vid(0, 0), 0));  // along u
    in.constraints.push_back(pin(vid(0, 0), 1, 2));
    in.constraints.push_back(pin(vid(N, 0), 4, 2));
    const cuv::Result r = cuv::unwrap(in);
    const Eigen::MatrixXd uv = vertex_uv(in, r);
    EXPECT_LT((uv.row(vid(0, 0)) - Eigen::RowVector2d(1, 2)).norm(), 1e-12) << sense;
    EXPECT_LT((uv.row(vid(N, 0)) - Eigen::RowVector2d(4, 2)).norm(), 1e-12) << sense;
    EXPECT_LT(line_residual(uv, across), 1e-9) << sense;
    EXPECT_LT(std::abs(uv(across.back(), 1) - uv(across.front(), 1)), 1e-9) << sense;  // along u
    EXPECT_EQ(count_flipped(r), 0) << sense;
    const double scale = 3 / border;
    EXPECT_NEAR(uv_area(r) / (scale * scale * uv_area(unpinned)), 1.0, 0.02) << sense;
  }
}

// The grid's faces in the quads of rows r0..r1-1 and columns s0..s1-1, as a region.
void add_quads(cuv::Constraint& region, int r0, int r1, int s0, int s1) {
  region.type = cuv::ConstraintType::Region;
  for (int r = r0; r < r1; ++r)
    for (int s = s0; s < s1; ++s) {
      region.faces.push_back(2 * (r * N + s));
      region.faces.push_back(2 * (r * N + s) + 1);
    }
}

// A pin where a turn by 0.5 rad and a scale of 2 of the flat grid put v
// (then moved by du, dv).
cuv::Constraint turned_pin(const cuv::MeshInput& in, int v, double du = 0, double dv = 0) {
  const double c = 2 * std::cos(0.5), s = 2 * std::sin(0.5);
  const double x = in.vertices(v, 0), y = in.vertices(v, 1);
  return pin(v, 3 + c * x - s * y + du, -1 + s * x + c * y + dv);
}

// Every pin among the constraints from the first on holds its UV.
void expect_pins_held(const cuv::MeshInput& in, const Eigen::MatrixXd& uv, const std::string& what) {
  for (size_t k = 1; k < in.constraints.size(); ++k) {
    const cuv::Constraint& p = in.constraints[k];
    EXPECT_LT((uv.row(p.vertex).transpose() - p.uv).norm(), 1e-12) << what << ", constraint " << k;
  }
}

// A line, a shape or a region with two pinned vertices fixes the map's turn
// outright: the pins' direction is where the edges between them point.
// Taken instead from a least-squares fit to all the pins, as a third pin
// moved away pulls it, the turn missed that direction, and step 2 refused
// the pins ("cannot all hold in the plane").
TEST(Constraints, AConstraintHoldingTwoPinsTakesTheMapsTurnFromThem) {
  cuv::MeshInput in = grid(N);
  cuv::Constraint region;
  add_quads(region, 4, 8, 4, 12);
  const std::vector<int> across = row_chain(N / 2, 2, N - 2);
  std::vector<int> bent = across;
  bent.push_back(vid(N - 2, N / 2 + 1));  // a corner: a shape, not a line
  cuv::Constraint shape = line(bent);
  shape.type = cuv::ConstraintType::Shape;
  const std::vector<std::pair<cuv::Constraint, std::pair<int, int>>> holding = {
      {line(across), {across.front(), across.back()}},
      {shape, {across.front(), bent.back()}},
      {region, {vid(4, 4), vid(12, 8)}}};
  for (const auto& [constraint, pinned] : holding) {
    const std::string what = std::to_string(int(constraint.type));
    // the third pin moved off where the rest of the grid would put it
    in.constraints = {constraint, turned_pin(in, pinned.first), turned_pin(in, pinned.second),
                      turned_pin(in, vid(N / 2, N), 0.1, 0.05)};
    const cuv::Result r = cuv::unwrap(in);
    const Eigen::MatrixXd uv = vertex_uv(in, r);
    expect_pins_held(in, uv, what);
    if (constraint.type == cuv::ConstraintType::Line) EXPECT_LT(line_residual(uv, across), 1e-9);
    if (constraint.type == cuv::ConstraintType::Shape) EXPECT_LT(shape_residual(in, uv, bent), 1e-9);
    if (constraint.type == cuv::ConstraintType::Region) EXPECT_LT(region_residual(in, r, region.faces), 1e-9);
    EXPECT_EQ(count_flipped(r), 0) << what;
  }
}

// A region in two pieces: its pinned pair on the second piece, the first
// piece holding one pin. Walked from the first piece's pin, the pair was
// never reached, no turn was set, and step 2 refused the pins.
TEST(Constraints, ARegionInTwoPiecesTakesTheTurnFromThePinnedPairOnEither) {
  cuv::MeshInput in = grid(N);
  cuv::Constraint region;
  add_quads(region, 1, 3, 1, 3);   // vertices s, r in 1..3
  add_quads(region, 8, 12, 4, 12); // vertices s in 4..12, r in 8..12
  in.constraints = {region, turned_pin(in, vid(2, 2), 0.02, -0.03), turned_pin(in, vid(4, 8)),
                    turned_pin(in, vid(12, 12)), turned_pin(in, vid(N / 2, N), 0.1, 0.05)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  expect_pins_held(in, uv, "two pieces");
  EXPECT_LT(region_residual(in, r, region.faces), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

// Two edges leaving a vertex in one direction fold the faces between them,
// however they are given: an error at once, not a map full of flips (the
// two lines at 0 degrees left 24 faces flipped on this grid).
TEST(ConstraintErrors, AnAngleThatFoldsTheFacesAtAVertex) {
  const int c = vid(N / 2, N / 2), right = vid(N / 2 + 1, N / 2), up = vid(N / 2, N / 2 + 1);
  cuv::MeshInput in = grid(N);
  const std::vector<int> across = row_chain(N / 2, N / 2, N / 2 + 5), stem = grid_column(N, N / 2, N / 2, N / 2 + 5);
  for (const auto& [a, b, p, q, degrees] :
       std::vector<std::tuple<int, int, int, int, double>>{{c, right, c, up, 0}, {c, right, c, up, 360},
                                                           {right, c, c, up, 180}, {right, c, up, c, 0}}) {
    in.constraints = {line(across), line(stem), angle(a, b, p, q, degrees)};
    EXPECT_NE(error_of(in).find("constraint 2 (angle): its two edges would leave vertex " + std::to_string(c) +
                                " in the same direction"),
              std::string::npos)
        << error_of(in);
  }
  in.constraints = {line(across), line(stem), angle(right, c, c, up, 0)};  // the stem runs on from the row
  EXPECT_EQ(count_flipped(cuv::unwrap(in)), 0);
}

// Two angles can do it together: arms at 180 and 180 degrees from a third
// put the first and the third in one direction (23 faces flipped on
// mech-holes-shark's stars of that kind, 183 on lion-head's).
TEST(ConstraintErrors, TwoAnglesThatFoldTheFacesAtAVertex) {
  const int c = vid(N / 2, N / 2), right = vid(N / 2 + 1, N / 2), up = vid(N / 2, N / 2 + 1);
  const int left = vid(N / 2 - 1, N / 2);
  cuv::MeshInput in = grid(N);
  std::vector<int> leftward = row_chain(N / 2, N / 2 - 5, N / 2);
  std::reverse(leftward.begin(), leftward.end());
  const std::vector<cuv::Constraint> arms = {line(row_chain(N / 2, N / 2, N / 2 + 5)),
                                             line(grid_column(N, N / 2, N / 2, N / 2 + 5)), line(leftward)};
  in.constraints = arms;
  in.constraints.push_back(angle(c, right, c, up, 180));
  in.constraints.push_back(angle(c, up, c, left, 180));
  EXPECT_NE(error_of(in).find("constraints 3, 4: together they would have two edges leave vertex " +
                              std::to_string(c) + " in the same direction"),
            std::string::npos)
      << error_of(in);
  in.constraints = arms;  // three angles that contradict each other are no fold: step 1 names them
  in.constraints.push_back(angle(c, right, c, up, 90));
  in.constraints.push_back(angle(c, up, c, left, 90));
  in.constraints.push_back(angle(c, right, c, left, 90));
  EXPECT_EQ(error_of(in).find("in the same direction"), std::string::npos) << error_of(in);
  EXPECT_NE(error_of(in).find("conflict"), std::string::npos) << error_of(in);
  in.constraints = arms;  // at 90 and 90 the left arm runs on from the right one
  in.constraints.push_back(angle(c, right, c, up, 90));
  in.constraints.push_back(angle(c, up, c, left, 90));
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(line_residual(vertex_uv(in, r), grid_row(N, N / 2, N / 2 - 5, N / 2 + 5)), 1e-9);
}

// Two lines whose pins point them apart: the message names the pins too.
TEST(ConstraintErrors, PinnedLinesAtOdds) {
  cuv::MeshInput in = grid(N);
  const auto across = row_chain(N / 2, 2, N - 2), up = grid_column(N, N / 2, N / 2 + 2, N - 2);
  in.constraints = {line(across), line(up), pin(across.front(), 0.125, 0.5), pin(across.back(), 0.875, 0.5),
                    pin(up.front(), 0.5, 0.625), pin(up.back(), 0.6, 0.875)};
  EXPECT_NE(error_of(in).find("cannot all hold in the plane with the pins (constraints 2, 3, 4, 5)"),
            std::string::npos)
      << error_of(in);
}

TEST(Constraints, EverythingTogether) {
  cuv::MeshInput in = bumpy_grid();
  const auto across = row_chain(2, 1, N - 1), loop = hexagon(5, 5, 3);
  in.constraints = {line(across, 'u'), circle(loop), angle(vid(1, 13), vid(2, 13), vid(1, 2), vid(2, 2), 10.0)};
  const cuv::Result r = cuv::unwrap(in);
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  EXPECT_LT(line_residual(uv, across), 1e-9);
  EXPECT_LT(circle_residual(uv, loop), 1e-9);
  EXPECT_LT(std::abs(uv_angle(uv, vid(1, 13), vid(2, 13), vid(1, 2), vid(2, 2)) - 10 * M_PI / 180), 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

// ---- conflicts and malformed constraints ----------------------------------

TEST(ConstraintErrors, TwoEdgesOfOneTriangleCannotBeParallel) {
  cuv::MeshInput in = bumpy_grid();  // triangle 0 is (0, 1, N+2)
  in.constraints = {angle(vid(0, 0), vid(1, 0), vid(1, 0), vid(1, 1), 0.0)};
  EXPECT_NE(error_of(in).find("constraint 0 (angle): the angle between two edges of the single triangle 0 cannot change"),
            std::string::npos)
      << error_of(in);
}

TEST(ConstraintErrors, NonDevelopableRegion) {
  cuv::MeshInput in = bumpy_grid();
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Region;
  for (int f = 0; f < in.triangles.rows(); ++f) c.faces.push_back(f);
  in.constraints = {line(row_chain(1, 1, 4)), c};
  EXPECT_NE(error_of(in).find("constraint 1 (region): the region is not developable: vertex"), std::string::npos)
      << error_of(in);
}

TEST(ConstraintErrors, CircleThatIsNotClosed) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = {circle(row_chain(4, 2, 8))};
  EXPECT_EQ(error_of(in), "constraint 0 (circle): vertices " + std::to_string(vid(8, 4)) + " and " +
                              std::to_string(vid(2, 4)) + " (closing the loop) are not joined by a mesh edge");
}

TEST(ConstraintErrors, AnglesThatCannotAllHold) {
  cuv::MeshInput in = bumpy_grid();
  const int a = vid(2, 2), b = vid(3, 2), c = vid(12, 10), d = vid(12, 11), e = vid(6, 13), f = vid(7, 14);
  in.constraints = {angle(a, b, c, d, 90), angle(c, d, e, f, 90), angle(a, b, e, f, 45)};
  EXPECT_NE(error_of(in).find("constraints 0, 1, 2 conflict"), std::string::npos) << error_of(in);
}

TEST(ConstraintErrors, LineThroughASingleTriangleCorner) {
  cuv::MeshInput in = bumpy_grid();
  // (1,1) -> (2,1) -> (2,2): the corner's inside is one triangle of quad (1,1)
  in.constraints = {line({vid(1, 1), vid(2, 1), vid(2, 2)})};
  EXPECT_NE(error_of(in).find("constraint 0 (line): the angle at vertex " + std::to_string(vid(2, 1)) +
                              " (inside the single triangle"),
            std::string::npos)
      << error_of(in);
}

TEST(ConstraintErrors, Malformed) {
  cuv::MeshInput in = bumpy_grid();
  in.constraints = {line({0, 999})};
  EXPECT_EQ(error_of(in), "constraint 0 (line): vertex 999 is out of range 0..288");
  in.constraints = {line({vid(0, 0), vid(5, 5)})};
  EXPECT_NE(error_of(in).find("are not joined by a mesh edge"), std::string::npos);
  in.constraints = {circle({vid(0, 0), vid(1, 0)})};
  EXPECT_EQ(error_of(in), "constraint 0 (circle): a circle needs at least 3 vertices");
  in.constraints = {line({vid(3, 3), vid(4, 3), vid(3, 3)})};
  EXPECT_NE(error_of(in).find("appears twice"), std::string::npos);
}

TEST(ConstraintErrors, ChainCrossingASeam) {
  cuv::MeshInput in = grid(4);  // cut along the column x = 0.5
  in.seams.resize(4, 2);
  for (int r = 0; r < 4; ++r) in.seams.row(r) << 5 * r + 2, 5 * (r + 1) + 2;
  in.constraints = {line({5 * 2 + 1, 5 * 2 + 2, 5 * 2 + 3})};
  EXPECT_EQ(error_of(in), "constraint 0 (line): the chain crosses a seam at vertex 12; split it there");
}

TEST(Constraints, LineAlongASeamIsStraightOnBothSides) {
  cuv::MeshInput in = open_tube_with_seam(6, 24);
  std::vector<int> seam_line;
  for (int r = 0; r <= 6; ++r) seam_line.push_back(r * 24);
  // bend the tube so that the seam is not straight by itself
  for (int i = 0; i < in.vertices.rows(); ++i) in.vertices(i, 0) += 0.3 * std::sin(in.vertices(i, 2) * 2);
  in.constraints = {line(seam_line)};
  const cuv::Result r = cuv::unwrap(in);
  EXPECT_LT(r.constraints.at(0).residual, 1e-9);
  EXPECT_EQ(count_flipped(r), 0);
}

}  // namespace
}  // namespace cuv_test
