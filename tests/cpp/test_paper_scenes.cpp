// The paper's four test scenes (§5.2, Figures 6 to 9), rebuilt on synthetic
// curved meshes. Every constraint is measured from the UVs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

constexpr int N = 16;
int vid(int s, int r) { return grid_vertex(N, s, r); }

// Smooth bumps of compact support (the mesh is exactly flat outside them).
struct Bump {
  double x, y, radius, height;
};
double bumps(double x, double y, const std::vector<Bump>& list) {
  double z = 0;
  for (const Bump& b : list) {
    const double rho2 = ((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (b.radius * b.radius);
    if (rho2 < 1) z += b.height * std::pow(1 - rho2, 3);
  }
  return z;
}

// Keeps the triangles for which keep(s, r) of their lattice cell is true.
cuv::MeshInput without_cells(cuv::MeshInput in, const std::function<bool(double, double)>& remove) {
  std::vector<Eigen::RowVector3i> kept;
  for (int t = 0; t < in.triangles.rows(); ++t) {
    double s = 0, r = 0;
    for (int k = 0; k < 3; ++k) {
      s += (in.triangles(t, k) % (N + 1)) / 3.0;
      r += (in.triangles(t, k) / (N + 1)) / 3.0;
    }
    if (!remove(s, r)) kept.push_back(in.triangles.row(t));
  }
  in.triangles.resize(kept.size(), 3);
  for (size_t t = 0; t < kept.size(); ++t) in.triangles.row(t) = kept[t];
  return in;
}

std::vector<int> row(int r, int s0, int s1) { return grid_row(N, r, s0, s1); }
std::vector<int> column(int s, int r0, int r1) { return grid_column(N, s, r0, r1); }
std::vector<int> hexagon(int s0, int r0, int k) { return grid_hexagon(N, s0, r0, k); }

cuv::Constraint chain(cuv::ConstraintType type, std::vector<int> v, char axis = 0, bool closed = false) {
  cuv::Constraint c;
  c.type = type;
  c.vertices = std::move(v);
  c.axis = axis;
  c.closed = closed || type == cuv::ConstraintType::Circle;
  return c;
}
cuv::Constraint region(const cuv::MeshInput& in, int rows) {
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Region;
  for (int t = 0; t < in.triangles.rows(); ++t) {
    bool low = true;
    for (int k = 0; k < 3; ++k) low = low && in.triangles(t, k) / (N + 1) <= rows;
    if (low) c.faces.push_back(t);
  }
  return c;
}

// Every constraint's residual from the UVs; the worst one.
double worst_residual(const cuv::MeshInput& in, const cuv::Result& r) {
  const Eigen::MatrixXd uv = vertex_uv(in, r);
  double worst = 0;
  for (const cuv::Constraint& c : in.constraints) {
    double res = 0;
    switch (c.type) {
      case cuv::ConstraintType::Line: {
        res = line_residual(uv, c.vertices);
        if (c.axis) {
          const Eigen::Vector2d d = uv.row(c.vertices.back()) - uv.row(c.vertices.front());
          res = std::max(res, std::abs(c.axis == 'u' ? d.y() : d.x()) / d.norm());
        }
        break;
      }
      case cuv::ConstraintType::Circle: res = circle_residual(uv, c.vertices); break;
      case cuv::ConstraintType::Shape: res = shape_residual(in, uv, c.vertices); break;
      case cuv::ConstraintType::Region: res = region_residual(in, r, c.faces); break;
      default: break;
    }
    worst = std::max(worst, res);
  }
  return worst;
}

void expect_scene(const char* name, const cuv::MeshInput& in) {
  const cuv::Result r = cuv::unwrap(in);
  const double worst = worst_residual(in, r);
  std::printf("[ scene    ] %s: %zu constraints, worst residual %.2e, %d flipped, %d re-weighting iterations\n",
              name, in.constraints.size(), worst, count_flipped(r), r.iterations);
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(count_flipped(r), 0);
  EXPECT_LT(max_corner_gap(in, r, false), 1e-12);
}

using T = cuv::ConstraintType;

// Figure 6: a surface with a hole; the hole becomes a circle, one curve
// keeps its shape, another becomes a line.
TEST(PaperScenes, HoleCircleShapeAndLine) {
  const std::vector<Bump> b{{0.5, 0.5, 0.35, 0.3}};
  cuv::MeshInput in = grid(N, [&](double x, double y) { return bumps(x, y, b); });
  // remove the cells inside the hexagon (5,5)-(8,5)-(11,8)-(11,11)-(8,11)-(5,8)
  in = without_cells(in, [](double s, double r) {
    return r > 5 && r < 11 && s > 5 && s < 11 && s - r < 3 && r - s < 3;
  });
  in.constraints = {chain(T::Shape, row(4, 1, 15)), chain(T::Circle, hexagon(5, 5, 3)),
                    chain(T::Line, row(12, 1, 15))};
  expect_scene("figure 6 (hole -> circle, shape, line)", in);
}

// Figure 7: a line, and a planar non-convex boundary that keeps its shape.
TEST(PaperScenes, LineAndNonConvexBoundaryShape) {
  const std::vector<Bump> b{{0.3, 0.3, 0.2, 0.25}};
  cuv::MeshInput in = grid(N, [&](double x, double y) { return bumps(x, y, b); });
  in = without_cells(in, [](double s, double r) { return s > 8 && r > 8; });  // an L
  const std::vector<int> boundary = boundary_loop(in, vid(0, 0));
  in.constraints = {chain(T::Line, row(5, 1, 7)), chain(T::Shape, boundary, 0, /*closed=*/true)};
  expect_scene("figure 7 (line, non-convex boundary shape)", in);
}

// Figure 8: a planar region and a boundary curve keep their shape while ten
// lines form aligned rectangles (five along u, five along v).
TEST(PaperScenes, RegionBoundaryCurveAndTenAlignedLines) {
  cuv::MeshInput in = cylinder_patch(N, 0.5, 2.0);
  const std::vector<Bump> b{{0.5, 0.55, 0.3, 0.15}};
  for (int r = 0; r <= N; ++r)
    for (int s = 0; s <= N; ++s) {  // push the rolled grid outwards by the bump
      const double a = 2.0 * s / N;
      const double z = bumps(s / double(N), r / double(N), b);
      in.vertices(vid(s, r), 0) += z * std::sin(a);
      in.vertices(vid(s, r), 2) -= z * std::cos(a);
    }
  in.constraints = {region(in, 2), chain(T::Shape, row(N, 0, N))};
  for (auto [s0, s1, r] : {std::array<int, 3>{2, 6, 5}, {10, 14, 5}, {2, 6, 12}, {10, 14, 12}, {7, 9, 14}})
    in.constraints.push_back(chain(T::Line, row(r, s0, s1), 'u'));
  for (auto [s, r0, r1] : {std::array<int, 3>{2, 7, 10}, {14, 7, 10}, {6, 7, 10}, {10, 7, 10}, {8, 4, 6}})
    in.constraints.push_back(chain(T::Line, column(s, r0, r1), 'v'));
  expect_scene("figure 8 (region, boundary shape, 10 aligned lines)", in);
}

// Figure 9: a planar region and a planar curve keep their shape while two
// loops become circles.
TEST(PaperScenes, RegionCurveAndTwoCircles) {
  const std::vector<Bump> b{{0.3, 0.5, 0.15, 0.15}, {0.7, 0.5, 0.15, 0.2}, {0.5, 0.8, 0.12, 0.15}};
  cuv::MeshInput in = grid(N, [&](double x, double y) { return bumps(x, y, b); });
  in.constraints = {region(in, 2), chain(T::Shape, row(13, 1, 15)), chain(T::Circle, hexagon(3, 6, 2)),
                    chain(T::Circle, hexagon(9, 6, 2))};
  expect_scene("figure 9 (region, curve, two circles)", in);
}

}  // namespace
}  // namespace cuv_test
