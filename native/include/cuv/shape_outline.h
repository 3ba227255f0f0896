#pragma once
// What a `shape` constraint keeps: its chain's vertices projected onto their
// best-fit plane, the plane's normal turned to the side of the surface along
// the chain. Shared by the lowering (the rows' target angles) and the
// measurement of the result, so that both read the same outline.

#include <vector>

#include <Eigen/Core>

#include "cuv/chains.h"
#include "cuv/mesh.h"

namespace cuv {

// The side's vertices in order (closed: without repeating the first) in the
// chain's plane. The normal's sign comes from the unit normals of the faces
// on either side of the side's halfedges.
std::vector<Eigen::Vector2d> shape_outline(const TriMesh& mesh, const ChainSide& side, bool closed);

// The outline's angle on its left at each vertex, in [0, 2 pi) (pi at the
// ends of an open one).
std::vector<double> left_angles(const std::vector<Eigen::Vector2d>& outline, bool closed);

// How many times a closed outline turns, counter-clockwise positive: the sum
// of pi - left angle over its vertices, / 2 pi, to the nearest integer.
int turning_number(const std::vector<double>& left);

}  // namespace cuv
