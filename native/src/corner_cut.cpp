#include "cuv/corner_cut.h"

#include <algorithm>

#include "cuv/edge_table.h"
#include "cuv/union_find.h"

namespace cuv {
namespace {

// Component labels 0..k-1, in the order of each component's smallest node.
std::vector<int64_t> labels(UnionFind& sets, int n) {
  std::vector<int64_t> of_root(static_cast<size_t>(n), -1), out(static_cast<size_t>(n));
  int64_t next = 0;
  for (int x = 0; x < n; ++x) {
    int64_t& label = of_root[static_cast<size_t>(sets.find(x))];
    if (label < 0) label = next++;
    out[static_cast<size_t>(x)] = label;
  }
  return out;
}

}  // namespace

CornerCut cut_corners(const MatX3i& F, const std::vector<uint64_t>& seams) {
  const int m = static_cast<int>(F.rows());
  const EdgeTable edges(F);
  CornerCut out;
  out.side_order.reserve(static_cast<size_t>(3 * m));
  out.joined_side.assign(static_cast<size_t>(3 * m), 0);
  UnionFind corners(3 * m), triangles(m);
  for (const auto& [begin, end] : edges.groups()) {
    const std::vector<EdgeUse>& uses = edges.uses();
    for (size_t i = begin; i < end; ++i) out.side_order.push_back(3 * uses[i].face + uses[i].corner);
    if (std::binary_search(seams.begin(), seams.end(), uses[begin].key)) continue;
    for (size_t i = begin + 1; i < end; ++i) {
      const EdgeUse& x = uses[i - 1];
      const EdgeUse& y = uses[i];
      triangles.unite(x.face, y.face);
      for (const auto& [p, q] : corners_across(x, y)) corners.unite(p, q);
      out.joined_side[static_cast<size_t>(3 * x.face + x.corner)] = 1;
      out.joined_side[static_cast<size_t>(3 * y.face + y.corner)] = 1;
    }
  }
  out.copy_of_corner = labels(corners, 3 * m);
  out.island_of_triangle = labels(triangles, m);
  return out;
}

}  // namespace cuv
