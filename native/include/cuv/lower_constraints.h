#pragma once
// High-level constraints -> what the two steps need, per island (design.md's
// constraint table):
//   step 1: edges whose extra rotation is fixed at 0, extra angle rows, and
//           the hole rows that a constraint replaces;
//   step 2: groups of edges mapped exactly to a common multiple (alpha) of
//           their rotated 3D vectors, pins, and the edge that fixes the axis.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cuv/homology.h"
#include "cuv/islands.h"
#include "cuv/local_frames.h"
#include "cuv/unwrap.h"

namespace cuv {

// An island ready for both steps: topology, normalised geometry, frames.
struct PreparedIsland {
  Topology topology;
  LocalFrames frames;
  double scale = 1;  // normalised length * scale = input length
};

// sum over `crossed` of sign * w = target - fixed_angle (the part no rotation changes).
struct AngleRow {
  std::vector<TriMesh::HalfedgeHandle> crossed;
  double target = 0, fixed_angle = 0;
  double modulus = 0;  // > 0: the right-hand side is only defined modulo this
  int owner = -1;      // constraint index
  std::string owner_name;  // "constraint 3 (circle)", for messages
  std::string where;   // "at vertex 12", for messages
};

struct EdgeGroup {
  std::vector<TriMesh::HalfedgeHandle> halfedges;
  std::vector<double> factor;  // target length / 3D length, per halfedge
  bool alpha_per_edge = false;  // lines and angle edges: each edge its own scale
  int owner = -1;
  // Squared target lengths of the edges the scale sizes without a row of
  // their own, since their rows would be dependent: a closed chain's
  // closing edge, a region's edges off its spanning forest. They count in
  // the scale's stiffness (Stitcher::initial_scale_weights), which then
  // does not depend on where a loop starts or how the forest was grown.
  double implied_squared_length = 0;
};

struct PinTarget {
  int vertex = -1;      // island vertex
  Eigen::Vector2d uv;   // in normalised units
  int owner = -1;
};

struct AxisEdge {
  TriMesh::HalfedgeHandle halfedge;
  char axis = 'u';
  int sense = 0;  // Constraint::sense
  int owner = -1;
};

struct IslandConstraints {
  std::vector<int> zero_edge;      // per edge: the first constraint that fixes w at 0 there, or -1
  std::vector<char> hole_replaced; // per boundary loop: its default row is dropped
  std::vector<AngleRow> rows;
  std::vector<EdgeGroup> groups;
  std::vector<PinTarget> pins;
  std::vector<AxisEdge> axes;      // the first fixes the island's rotation
};

// Throws InputError naming the constraint for malformed or infeasible input.
std::vector<IslandConstraints> lower_constraints(const MeshInput& input,
                                                 const std::vector<Island>& islands,
                                                 const std::vector<PreparedIsland>& prepared);

// UV direction of halfedge h given the per-face frame rotations theta (the
// face on its left, or the opposite face reversed on the boundary).
double uv_direction(const TriMesh& mesh, const LocalFrames& frames,
                    const std::vector<double>& theta, TriMesh::HalfedgeHandle h);

}  // namespace cuv
