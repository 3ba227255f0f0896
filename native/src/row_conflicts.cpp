#include "cuv/row_conflicts.h"

#include <algorithm>
#include <map>
#include <set>

#include "cuv/union_find.h"

namespace cuv {

std::vector<MissedRows> missed_row_groups(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& r,
                                          double threshold, const std::vector<int>& row_owner, int n_free) {
  const int cols = static_cast<int>(C.cols());
  auto node = [&](int c) { return c < 2 * n_free ? c % n_free : c - n_free; };  // u and v as one
  UnionFind components(std::max(1, cols - n_free));
  std::vector<int> row_node(C.rows(), -1);
  for (int c = 0; c < C.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, c); it; ++it) {
      int& first = row_node[it.row()];
      if (first < 0) first = node(c);
      else components.unite(first, node(c));
    }
  std::map<int, std::pair<std::set<int>, double>> by_component;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (!(std::abs(r(i)) > threshold)) continue;
    // (rows of fixed vertices alone make a group of their own)
    auto& [owners, worst] = by_component[row_node[i] >= 0 ? components.find(row_node[i]) : -1];
    owners.insert(row_owner[i]);
    worst = std::max(worst, std::abs(r(i)));
  }
  std::vector<MissedRows> groups;
  for (const auto& [component, group] : by_component)
    groups.push_back({std::vector<int>(group.first.begin(), group.first.end()), group.second});
  std::sort(groups.begin(), groups.end(), [](const MissedRows& a, const MissedRows& b) { return a.owners < b.owners; });
  return groups;
}

}  // namespace cuv
