// The circle through a polygon's vertices, from its side lengths, and the
// circle's vertices spaced anew to give some vertices fixed angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include "cuv/cyclic_polygon.h"

namespace cuv_test {
namespace {

double degrees(double radians) { return radians * 180 / M_PI; }

// The angle at the vertex between sides a and b, opposite side c.
double law_of_cosines(double a, double b, double c) { return std::acos((a * a + b * b - c * c) / (2 * a * b)); }

TEST(CyclicPolygon, AnAcuteTrianglesAnglesAreItsOwn) {
  const std::vector<double> angle = cuv::cyclic_polygon_angles({1.0, 1.1, 1.2});
  EXPECT_NEAR(angle[0], law_of_cosines(1.2, 1.0, 1.1), 1e-12);  // vertex 0: sides 2 and 0
  EXPECT_NEAR(angle[1], law_of_cosines(1.0, 1.1, 1.2), 1e-12);
  EXPECT_NEAR(angle[2], law_of_cosines(1.1, 1.2, 1.0), 1e-12);
}

// With the centre outside (a side spans more than half the circle), the two
// ends of the longest side came out swapped before.
TEST(CyclicPolygon, AnObtuseTrianglesAnglesAreItsOwn) {
  const std::vector<double> angle = cuv::cyclic_polygon_angles({1.0, 1.2, 1.9});
  EXPECT_NEAR(degrees(angle[0]), degrees(law_of_cosines(1.9, 1.0, 1.2)), 1e-9);  // 33.5
  EXPECT_NEAR(degrees(angle[1]), degrees(law_of_cosines(1.0, 1.2, 1.9)), 1e-9);  // 119.2
  EXPECT_NEAR(degrees(angle[2]), degrees(law_of_cosines(1.2, 1.9, 1.0)), 1e-9);  // 27.4
}

TEST(CyclicPolygon, ArcsSpanTheCircleAndGiveTheChords) {
  const std::vector<double> sides = {1.0, 0.3, 0.4, 0.5, 1.6};  // centre outside
  const cuv::CyclicPolygon p = cuv::cyclic_polygon(sides);
  EXPECT_NEAR(std::accumulate(p.arcs.begin(), p.arcs.end(), 0.0), 2 * M_PI, 1e-12);
  EXPECT_GT(p.arcs[4], M_PI);
  for (size_t i = 0; i < sides.size(); ++i) EXPECT_NEAR(2 * p.radius * std::sin(p.arcs[i] / 2), sides[i], 1e-12);
}

TEST(CyclicPolygon, FixedAnglesSpaceTheVerticesAnew) {
  const std::vector<double> arcs(12, 2 * M_PI / 12);  // a regular 12-gon: 150 degrees inside
  std::vector<std::optional<double>> fixed(12);
  fixed[3] = 150.01 * M_PI / 180;
  fixed[8] = 149.0 * M_PI / 180;
  const std::vector<double> spaced = cuv::arcs_with_fixed_angles(arcs, fixed);
  ASSERT_EQ(spaced.size(), 12u);
  EXPECT_NEAR(std::accumulate(spaced.begin(), spaced.end(), 0.0), 2 * M_PI, 1e-12);
  const std::vector<double> angle = cuv::inscribed_angles(spaced);
  EXPECT_NEAR(angle[3], *fixed[3], 1e-12);
  EXPECT_NEAR(angle[8], *fixed[8], 1e-12);
  for (double a : spaced) EXPECT_GT(a, 0);
}

TEST(CyclicPolygon, FixedAnglesNoCircleCanTakeGiveNoArcs) {
  const std::vector<double> arcs(8, 2 * M_PI / 8);
  std::vector<std::optional<double>> fixed(8);
  fixed[0] = fixed[4] = 60 * M_PI / 180;  // the arcs beside each would span 240 degrees
  EXPECT_TRUE(cuv::arcs_with_fixed_angles(arcs, fixed).empty());
  fixed[4].reset();
  fixed[0] = 200 * M_PI / 180;  // reflex: no polygon on a circle has it
  EXPECT_TRUE(cuv::arcs_with_fixed_angles(arcs, fixed).empty());
}

}  // namespace
}  // namespace cuv_test
