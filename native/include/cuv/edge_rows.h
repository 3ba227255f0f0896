#pragma once
// The step-2 constraint rows over all of an island's vertices:
//   u_j - u_i - alpha_g t_x = 0,  v_j - v_i - alpha_g t_y = 0
// for every constrained edge (t its rotated, scaled 3D vector), and
// u_p = pin_p for every pin. Unknowns: [u (n); v (n); alpha (scales)].

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"

namespace cuv {

struct EdgeRows {
  Eigen::SparseMatrix<double> C;  // rows x (2 n + scales)
  Eigen::VectorXd d;
  std::vector<int> owner;         // constraint index per row
  int scales = 0;                 // number of alpha unknowns
  // per scale: the squared target lengths of every edge it sizes, its
  // group's implied edges included (EdgeGroup::implied_squared_length)
  std::vector<double> sized;
};

// How a line's edges take their scales: step 2 gives each line one (its
// edges in their 3D proportions, stitch.h says why), the repair and the
// refinement each edge its own (the line stays straight, its edges may
// change length).
enum class LineScales { per_edge, shared };

// The target t of a group's k-th edge: its rotated 3D vector (the UV
// direction step 1's frames give it) at the group's length factor.
Eigen::Vector2d edge_target(const TriMesh& mesh, const LocalFrames& frames, const std::vector<double>& theta,
                            const EdgeGroup& group, size_t k);

EdgeRows build_edge_rows(const TriMesh& mesh, const LocalFrames& frames,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         bool with_pins, LineScales lines = LineScales::per_edge);

}  // namespace cuv
