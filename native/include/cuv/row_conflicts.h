#pragma once
// Which constraints step 2's edge rows blame when they cannot all hold,
// split into the independent conflicts, so that one failed solve names each.

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace cuv {

struct MissedRows {
  std::vector<int> owners;  // sorted
  double worst = 0;         // the largest |r| among the group's rows
};

// The owners of the rows of C x = d that miss (|r| > threshold), in groups:
// rows that share no unknown, even through other rows, cannot conflict
// with each other (a conflict is a cycle of constrained edges that cannot
// close up). C's columns are [u of n_free vertices, v of the same, scales];
// a vertex's u and v are one unknown here. Groups come in the order of
// their owners.
std::vector<MissedRows> missed_row_groups(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& r,
                                          double threshold, const std::vector<int>& row_owner, int n_free);

}  // namespace cuv
