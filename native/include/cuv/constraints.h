#pragma once
// The high-level geometric constraints (paper §3, C1-C5, plus pins), as the
// constraint file and the Python module give them. Indices are 0-based into
// the input mesh.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cuv {

enum class ConstraintType { Line, Circle, Angle, Shape, Region, Pin };

struct Constraint {
  ConstraintType type = ConstraintType::Line;
  std::vector<int> vertices;   // line, circle, shape: an ordered chain along mesh edges
  bool closed = false;         // circle: always; shape: when its first vertex is repeated last
  char axis = 0;               // line: 'u', 'v', or 0 for no axis
  int sense = 0;               // line with an axis: +1 runs from its first vertex to +axis, -1 to -axis, 0 either
  std::vector<int> faces;      // region
  std::array<std::array<int, 2>, 2> edges{};  // angle: two directed edges (a->b, c->d)
  double degrees = 0;          // angle: from the first edge to the second, counter-clockwise
  int vertex = -1;             // pin
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // pin
};

const char* type_name(ConstraintType type);

// The UV direction (an angle) of a line along `axis` that runs the way
// `sense` says, and the period it holds modulo: pi without a sense (either
// way along the axis), 2 pi with one.
inline double axis_angle(char axis, int sense) { return (axis == 'u' ? 0.0 : M_PI / 2) + (sense < 0 ? M_PI : 0.0); }
inline double axis_period(int sense) { return sense ? 2 * M_PI : M_PI; }

// "constraint 3 (circle)": how errors name a constraint.
std::string describe_constraint(int index, const Constraint& c);

// "2, 5, 7": constraint indices as errors list them, the first `most` of
// them and ", ..." after that.
template <class Indices>
std::string index_list(const Indices& indices, size_t most = std::numeric_limits<size_t>::max()) {
  std::string list;
  size_t shown = 0;
  for (int i : indices) {
    if (shown++ == most) return list + ", ...";
    list += (list.empty() ? "" : ", ") + std::to_string(i);
  }
  return list;
}

}  // namespace cuv
