#pragma once
// An undirected edge as a hashable key (smaller vertex index first).

#include <cstddef>
#include <functional>

namespace cuv {

struct EdgeKey {
  int a, b;
  EdgeKey(int u, int v) : a(u < v ? u : v), b(u < v ? v : u) {}
  bool operator==(const EdgeKey& o) const { return a == o.a && b == o.b; }
};

struct EdgeKeyHash {
  size_t operator()(const EdgeKey& e) const {
    return std::hash<long long>()((static_cast<long long>(e.a) << 32) ^ static_cast<unsigned>(e.b));
  }
};

}  // namespace cuv
