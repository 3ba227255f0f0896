#pragma once
// Which constraints' step 1 rows cannot hold together, for the error of a
// failed step 1 (solve_rotations): groups of constraint indices, each a
// least set that cannot hold with the vertex and hole rows. A closed chain
// around a hole replaces the hole's row (its own rows imply it); a set
// without it is checked with that row, as the solve without it would be.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/rotations.h"

namespace cuv {

// At most this many groups are named per island and solve: each costs
// checks, and on b9_mesh with its sharp lines aligned to U / V a scan for
// all of 4000 took minutes. The add-on solves again without them.
constexpr size_t kMostConflicts = 16;

// Rows A x = b, each owned by a constraint (or -1: always kept).
struct OwnedRows {
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
  std::vector<int> owner;
};

// The constraints' rows on the rotations that keep every vertex and hole
// row, the holes that a closed chain took among them (so that the check of
// a set without that chain is the solve's without it): w = w0 + D t. w0 is
// one solution of those rows; t a turn per face (one per cluster of faces
// that fixed edges, w = 0, join) and D t the difference of the turns
// across each edge, t(face(h1)) - t(face(h0)). Those are all the
// solutions when the vertex and hole rows are independent and leave no
// more freedom than that (no loop of fixed edges), which is checked. Rows
// C w = c then hold iff (C D) t = c - C w0 does: a row of a path's
// crossings becomes the difference of the turns at its two ends, so each
// check is a QR of a few terms per constraint row instead of the whole
// island's rows. None otherwise or without sys.mesh; the diagnosis then
// checks the island's rows themselves. The rows come in sys's order; the
// columns are the turns that they reach.
std::optional<OwnedRows> constraint_rows_on_turns(const RotationSystem& sys, const std::string& where);

// Each group ends with its culprit: the first constraint (in index order)
// that cannot hold with the ones before it that are kept. The scan goes on
// without each culprit and stops once the rest can all hold.
std::vector<std::vector<int>> conflicting_constraints(const RotationSystem& sys, const std::string& where);

}  // namespace cuv
