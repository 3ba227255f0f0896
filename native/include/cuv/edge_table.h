#pragma once
// Every undirected edge of a triangle list with the face corners that use
// it, found by one sort. Built once per unwrap and shared by validation and
// the seam cutting (a hash map of 3M edges took 1.4 s at 1M faces).

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "cuv/types.h"

namespace cuv {

// One use of an undirected edge by corner k of face f (the edge k -> k+1).
// 16 bytes: with an int corner it took 24, and the table of bunny00's 226k
// uses 8.4 ms to build instead of 5.1.
struct EdgeUse {
  uint64_t key;  // smaller vertex << 32 | larger vertex
  int face;
  uint8_t corner;
  bool forward;  // walks the edge from its smaller to its larger vertex
};

uint64_t edge_key(int a, int b);

class EdgeTable {
 public:
  // Indices must be valid (non-negative).
  explicit EdgeTable(const MatX3i& F);

  // [begin, end) ranges into uses(), one per undirected edge, by key;
  // inside a range the uses are by face.
  const std::vector<std::pair<size_t, size_t>>& groups() const { return groups_; }
  const std::vector<EdgeUse>& uses() const { return uses_; }
  bool contains(uint64_t key) const { return find(key) >= 0; }
  // Index into groups() of the edge with this key, or -1.
  long find(uint64_t key) const;

 private:
  std::vector<EdgeUse> uses_;
  std::vector<std::pair<size_t, size_t>> groups_;
};

// The two pairs of corners (3 f + k) that meet at the ends of an edge used
// by x and y: corner k of a face starts its use k -> k+1, so the same vertex
// starts the other face's use when the two walk the edge in opposite
// directions (consistent orientation).
std::array<std::pair<int, int>, 2> corners_across(const EdgeUse& x, const EdgeUse& y);

// Sorted keys of the seams (which must be edges of the table's mesh).
std::vector<uint64_t> seam_keys(const MatX2i& seams);

}  // namespace cuv
