#include "cuv/edge_chains.h"

#include <algorithm>
#include <utility>

namespace cuv {
namespace {

// One group's edges, [lo, hi), into `out`.
void split_group(const std::vector<std::array<int64_t, 2>>& pairs, const std::vector<int64_t>& kinds, int64_t lo,
                 int64_t hi, std::vector<char>& used, EdgeChains& out) {
  auto kind = [&](int64_t e) { return kinds.empty() ? int64_t{0} : kinds[e]; };
  // (vertex, edge) for both ends, by vertex then edge: each vertex's edges in id order
  std::vector<std::pair<int64_t, int64_t>> ends;
  ends.reserve(static_cast<size_t>(2 * (hi - lo)));
  for (int64_t e = lo; e < hi; ++e) ends.emplace_back(pairs[e][0], e), ends.emplace_back(pairs[e][1], e);
  std::sort(ends.begin(), ends.end());
  std::vector<int64_t> vertex, first{0};  // the distinct vertices, their runs in `ends`
  for (size_t i = 0; i < ends.size(); ++i) {
    if (i > 0 && ends[i].first == ends[i - 1].first) continue;
    if (i > 0) first.push_back(static_cast<int64_t>(i));
    vertex.push_back(ends[i].first);
  }
  first.push_back(static_cast<int64_t>(ends.size()));
  auto index_of = [&](int64_t v) {
    return static_cast<size_t>(std::lower_bound(vertex.begin(), vertex.end(), v) - vertex.begin());
  };
  // a chain passes through a vertex with two edges of one class
  auto through = [&](size_t i) {
    return first[i + 1] - first[i] == 2 && kind(ends[first[i]].second) == kind(ends[first[i] + 1].second);
  };
  auto walk = [&](int64_t start, int64_t edge) {
    out.nodes.push_back(start);
    int64_t at = start;
    bool closed = false;
    while (true) {
      used[edge - lo] = 1;
      out.edges.push_back(edge);
      at = pairs[edge][0] == at ? pairs[edge][1] : pairs[edge][0];
      if (at == start) {
        closed = true;
        break;
      }
      out.nodes.push_back(at);
      const size_t i = index_of(at);
      if (!through(i)) break;
      const int64_t a = ends[first[i]].second, b = ends[first[i] + 1].second;
      edge = a == edge ? b : a;
    }
    out.node_start.push_back(static_cast<int64_t>(out.nodes.size()));
    out.edge_start.push_back(static_cast<int64_t>(out.edges.size()));
    out.closed.push_back(closed);
    out.kind.push_back(kind(edge));
  };
  for (size_t i = 0; i < vertex.size(); ++i) {
    if (through(i)) continue;
    for (int64_t k = first[i]; k < first[i + 1]; ++k)
      if (!used[ends[k].second - lo]) walk(vertex[i], ends[k].second);
  }
  for (int64_t e = lo; e < hi; ++e)
    if (!used[e - lo]) walk(std::min(pairs[e][0], pairs[e][1]), e);
}

}  // namespace

EdgeChains split_chains(const std::vector<std::array<int64_t, 2>>& pairs, const std::vector<int64_t>& kinds,
                        const std::vector<int64_t>& bounds) {
  EdgeChains out;
  std::vector<char> used;
  for (size_t g = 0; g + 1 < bounds.size(); ++g) {
    out.group_start.push_back(static_cast<int64_t>(out.closed.size()));
    used.assign(static_cast<size_t>(bounds[g + 1] - bounds[g]), 0);
    split_group(pairs, kinds, bounds[g], bounds[g + 1], used, out);
  }
  out.group_start.push_back(static_cast<int64_t>(out.closed.size()));
  return out;
}

}  // namespace cuv
