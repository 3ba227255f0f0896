#pragma once
// Step 1 (paper §4.1): extra rotations w_e across interior edges, the
// minimum-norm solution of A w = b where each row makes a cycle of
// unfoldings close up in the plane:
//   interior vertex v:  sum of w around v (counter-clockwise) = 2 pi - angle sum at v
//   hole loop H:        sum over v in H of (pi - UV angle at v) = -2 pi
// The outer boundary needs no row (Gauss-Bonnet). Constraints add their
// angle rows, fix w = 0 across their edges and may replace a hole's row.
// Sign convention: w_e rotates the frame of face(h0) into face(h1), with
// h0 = mesh.halfedge_handle(e, 0); crossing the other way counts -w_e.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/homology.h"
#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"

namespace cuv {

struct RotationSystem {
  Eigen::SparseMatrix<double> A;  // rows x unknowns
  Eigen::VectorXd b;
  std::vector<int> unknown_of_edge;  // edge index -> column, -1 where w_e = 0
  // The first vertex_rows.size() rows are those island vertices' (they
  // take step 2's order by them, solve_rotations); for diagnostics the
  // rest are named in other_row_names ("hole 2", a constraint's angle), the
  // vertex rows by their vertex (a string each took 2 ms of bunny00's 37k).
  std::vector<int> vertex_rows;
  std::vector<std::string> other_row_names;
  std::vector<int> row_owner;  // constraint index, -1 for vertex and hole rows
  // Island vertex -> input vertex, so that row names are the input's (null:
  // the island's own numbers).
  const std::vector<int>* source_vertex = nullptr;
  // The rows of the holes whose row a closed chain's rows replaced (they
  // imply it), for the conflict diagnosis (rotation_conflicts.h): without
  // that constraint the hole's row holds again.
  Eigen::SparseMatrix<double> replaced_holes;
  Eigen::VectorXd replaced_holes_rhs;
  // The island's mesh, for the conflict diagnosis (rotation_conflicts.h;
  // null: it checks the rows as they are).
  const TriMesh* mesh = nullptr;
  std::string row_name(Eigen::Index row) const;
};

// Throws InputError naming the constraint when one of its rows has no free
// rotation left and does not hold as it is (e.g. an angle inside one triangle).
RotationSystem build_rotation_system(const TriMesh& mesh, const LocalFrames& frames,
                                     const Topology& topology,
                                     const IslandConstraints* constraints = nullptr);

// How solve_rotations found w.
struct RotationSolveInfo {
  std::string method;  // "normal equations" (CHOLMOD on A A^T) or "spqr" (min2norm)
  double analyse = 0, factorize = 0, solve = 0;  // seconds inside CHOLMOD (normal equations)
  double spqr = 0;                               // seconds inside SPQR (fallback)
};

// w per edge (0 on boundary and fixed edges), the minimum-norm solution:
// by the normal equations w = A^T y, (A A^T) y = b with CHOLMOD when A has
// full row rank (the usual case), else by SuiteSparseQR's min2norm.
// If the rows cannot all hold: InputError naming the constraints whose rows
// miss, or SolverError naming the row if no constraint is involved.
// vertex_order (may be empty): island vertices in the order the normal
// equations' factorisation eliminates their rows (step 2's, StitchAhead),
// the other rows after them; empty: AMD orders them.
std::vector<double> solve_rotations(const RotationSystem& system, const std::string& where,
                                    RotationSolveInfo* info = nullptr,
                                    const std::vector<int>& vertex_order = {});

// Sign of w_e when crossing the edge of h from face(h) to face(opposite(h)).
double crossing_sign(const TriMesh& mesh, TriMesh::HalfedgeHandle h);

}  // namespace cuv
