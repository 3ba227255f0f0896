#pragma once
// Angle constraints that fold the faces at a vertex. Two edges that leave an
// inner vertex in one direction close the faces on one side of them to a
// zero angle, and no map without flipped faces has that: whether one angle
// says so (0 degrees between the directions away from the vertex) or
// several do together (arms at 180 and 180 from a third: the first and the
// third coincide).

#include <optional>
#include <vector>

namespace cuv {

// One angle constraint between two edges at a shared inner vertex: the UV
// direction of the edge `to` leaves the vertex at, minus that of `from`, is
// `degrees` (edges by any ids unique at the vertex, e.g. halfedge indices).
struct AngleAtVertex {
  int owner = -1;   // constraint index
  int island = -1;
  int vertex = -1;  // island vertex
  int from = -1, to = -1;
  double degrees = 0;
};

struct AngleFold {
  int island = -1, vertex = -1;
  std::vector<int> owners;  // the constraints that fix the two directions relative to each other
};

// The first vertex where the angles put two edges in one direction, if any.
// (Angles that contradict each other are step 1's to name.)
std::optional<AngleFold> find_angle_fold(const std::vector<AngleAtVertex>& angles);

}  // namespace cuv
