#include "cuv/edge_table.h"

#include <algorithm>

namespace cuv {

uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<uint32_t>(std::min(a, b)), hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

// The uses bucketed by their smaller vertex (a counting sort, which keeps
// face order), then each vertex's few uses sorted by the larger one: linear
// in the faces, where one comparison sort of all the uses took 0.13 s of a
// 300k-face unwrap. (32-bit bucket counters: up to 1.4 billion faces.)
EdgeTable::EdgeTable(const MatX3i& F) {
  const int n = F.size() ? F.maxCoeff() + 1 : 0;
  std::vector<uint32_t> start(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++start[static_cast<size_t>(std::min(F(f, k), F(f, (k + 1) % 3))) + 1];
  for (size_t v = 0; v < static_cast<size_t>(n); ++v) start[v + 1] += start[v];
  uses_.resize(static_cast<size_t>(3 * F.rows()));
  std::vector<uint32_t> next(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      uses_[next[static_cast<size_t>(std::min(a, b))]++] = {edge_key(a, b), static_cast<int>(f), static_cast<uint8_t>(k), a < b};
    }
  for (size_t v = 0; v < static_cast<size_t>(n); ++v)  // insertion sort, stable: by face within a key
    for (size_t i = start[v] + 1; i < start[v + 1]; ++i) {
      const EdgeUse use = uses_[i];
      size_t j = i;
      for (; j > start[v] && uses_[j - 1].key > use.key; --j) uses_[j] = uses_[j - 1];
      uses_[j] = use;
    }
  groups_.reserve(uses_.size() / 2 + 1);
  for (size_t i = 0; i < uses_.size();) {
    size_t j = i;
    while (j < uses_.size() && uses_[j].key == uses_[i].key) ++j;
    groups_.push_back({i, j});
    i = j;
  }
}

long EdgeTable::find(uint64_t key) const {
  auto it = std::lower_bound(groups_.begin(), groups_.end(), key,
                             [&](const std::pair<size_t, size_t>& g, uint64_t k) { return uses_[g.first].key < k; });
  return it != groups_.end() && uses_[it->first].key == key ? static_cast<long>(it - groups_.begin()) : -1;
}

std::array<std::pair<int, int>, 2> corners_across(const EdgeUse& x, const EdgeUse& y) {
  const int xa = 3 * x.face + x.corner, xb = 3 * x.face + (x.corner + 1) % 3;
  const int ya = 3 * y.face + y.corner, yb = 3 * y.face + (y.corner + 1) % 3;
  if (x.forward != y.forward) return {{{xa, yb}, {xb, ya}}};
  return {{{xa, ya}, {xb, yb}}};
}

std::vector<uint64_t> seam_keys(const MatX2i& seams) {
  std::vector<uint64_t> keys;
  keys.reserve(static_cast<size_t>(seams.rows()));
  for (Eigen::Index s = 0; s < seams.rows(); ++s) keys.push_back(edge_key(seams(s, 0), seams(s, 1)));
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace cuv
