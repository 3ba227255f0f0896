#pragma once
// Constraints built for the tests, and the bumpy grid they are tried on.

#include <vector>

#include "cuv/unwrap.h"

namespace cuv_test {

// grid(n) lifted by a smooth bump of compact support around its centre:
// flat near the border, curved (its angle sums off 360 degrees) on the bump.
cuv::MeshInput bumpy_grid(int n);

cuv::Constraint line(std::vector<int> vertices, char axis = 0);
cuv::Constraint closed_chain(cuv::ConstraintType type, std::vector<int> vertices);
cuv::Constraint circle(std::vector<int> vertices);
cuv::Constraint closed_shape(std::vector<int> vertices);
// The angle from edge (a, b) to edge (c, d).
cuv::Constraint angle(int a, int b, int c, int d, double degrees);
cuv::Constraint pin(int vertex, double u, double v);
// Three angles between edges (a, b), (c, d) and (e, f) that cannot all hold:
// 90 and 90 degrees, and 45 from the first to the third.
std::vector<cuv::Constraint> conflicting_angles(int a, int b, int c, int d, int e, int f);

// `first` and `second` side by side (second moved 2 along x): two islands,
// second's vertices, faces and constraints numbered after first's.
cuv::MeshInput side_by_side(const cuv::MeshInput& first, const cuv::MeshInput& second);

}  // namespace cuv_test
