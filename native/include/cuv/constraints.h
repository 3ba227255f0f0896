#pragma once
// The high-level geometric constraints (paper §3, C1-C5, plus pins), as the
// constraint file and the Python module give them. Indices are 0-based into
// the input mesh.

#include <array>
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
  std::vector<int> faces;      // region
  std::array<std::array<int, 2>, 2> edges{};  // angle: two directed edges (a->b, c->d)
  double degrees = 0;          // angle: from the first edge to the second, counter-clockwise
  int vertex = -1;             // pin
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // pin
};

const char* type_name(ConstraintType type);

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
