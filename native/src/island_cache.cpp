#include "cuv/island_cache.h"

#include <algorithm>
#include <type_traits>

namespace cuv {
namespace {

class KeyWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T>
  void put_all(const std::vector<T>& values) {
    put(values.size());
    if (!values.empty()) bytes_.append(reinterpret_cast<const char*>(values.data()), sizeof(T) * values.size());
  }
  void put_halfedges(const std::vector<TriMesh::HalfedgeHandle>& halfedges) {
    put(halfedges.size());
    for (auto h : halfedges) put(h.idx());
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// The island's constraint indices by rank (-1 stays -1): the same for an
// island whose constraints kept their order while others were taken out.
class OwnerRanks {
 public:
  explicit OwnerRanks(const IslandConstraints& c) {
    auto add = [&](int owner) {
      if (owner >= 0) owners_.push_back(owner);
    };
    for (int owner : c.zero_edge) add(owner);
    for (const auto& r : c.rows) add(r.owner);
    for (const auto& g : c.groups) add(g.owner);
    for (const auto& p : c.pins) add(p.owner);
    for (const auto& a : c.axes) add(a.owner);
    std::sort(owners_.begin(), owners_.end());
    owners_.erase(std::unique(owners_.begin(), owners_.end()), owners_.end());
  }
  int operator()(int owner) const {
    if (owner < 0) return -1;
    return static_cast<int>(std::lower_bound(owners_.begin(), owners_.end(), owner) - owners_.begin());
  }

 private:
  std::vector<int> owners_;
};

void put_constraints(KeyWriter& key, const IslandConstraints& c) {
  const OwnerRanks rank(c);
  key.put(c.zero_edge.size());
  for (int owner : c.zero_edge) key.put(rank(owner));
  key.put_all(c.hole_replaced);
  key.put(c.rows.size());
  for (const AngleRow& r : c.rows) {
    key.put_halfedges(r.crossed);
    key.put(r.target), key.put(r.fixed_angle), key.put(r.modulus), key.put(rank(r.owner));
  }
  key.put(c.groups.size());
  for (const EdgeGroup& g : c.groups) {
    key.put_halfedges(g.halfedges);
    key.put_all(g.factor);
    key.put(g.alpha_per_edge), key.put(rank(g.owner)), key.put(g.implied_squared_length);
  }
  key.put(c.pins.size());
  for (const PinTarget& p : c.pins) key.put(p.vertex), key.put(p.uv.x()), key.put(p.uv.y()), key.put(rank(p.owner));
  key.put(c.axes.size());
  for (const AxisEdge& a : c.axes) key.put(a.halfedge.idx()), key.put(a.axis), key.put(a.sense), key.put(rank(a.owner));
}

// The options that steer the numerics (not threads, cancelling or the
// memory limit: those change whether a solve ends, not what it gives).
void put_options(KeyWriter& key, const Options& o) {
  key.put(o.max_iterations), key.put(o.flip_weight_increment), key.put(o.refine);
  key.put(o.minimize_distortion), key.put(o.refine_iterations), key.put(o.untangle_iterations);
  key.put(o.refine_tolerance), key.put(o.reweighting);
}

size_t solution_bytes(const IslandSolution& s) {
  return sizeof(IslandSolution) + sizeof(double) * size_t(s.uv.size()) + sizeof(int) * s.flipped.size();
}

}  // namespace

std::string island_key(const Island& island, const MatX3d& vertices, const IslandConstraints& constraints,
                       const Options& options) {
  KeyWriter key;
  key.put_all(island.triangles);
  key.put_all(island.corner_vertex);
  key.put_all(island.twin_side);
  key.put_all(island.source_vertex);
  for (int v : island.source_vertex) key.put(vertices(v, 0)), key.put(vertices(v, 1)), key.put(vertices(v, 2));
  put_constraints(key, constraints);
  put_options(key, options);
  return key.take();
}

bool IslandCache::find(const std::string& key, IslandSolution& out) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return false;
  out = it->second->solution;
  out.timings.clear();
  out.profile.clear();
  out.step2_iterations.clear();
  ++reused_;
  return true;
}

void IslandCache::keep(std::string key, const IslandSolution& solution) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (index_.count(key)) return;
  const size_t bytes = key.size() + solution_bytes(solution);
  if (bytes > budget_) return;
  while (bytes_ + bytes > budget_) {
    index_.erase(entries_.front().key);
    bytes_ -= entries_.front().bytes;
    entries_.pop_front();
  }
  entries_.push_back({std::move(key), solution, bytes});
  index_.emplace(entries_.back().key, std::prev(entries_.end()));
  bytes_ += bytes;
}

size_t IslandCache::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

size_t IslandCache::bytes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

}  // namespace cuv
