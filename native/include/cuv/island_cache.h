#pragma once
// Island solutions kept across unwraps of the same mesh. The add-on solves
// one object several times in a row (a first solve that chooses the lines'
// axes, runs that leave the sharp chains that cannot hold free, the steps
// that give way where faces stay flipped), and each run changes the
// constraints of a few islands: an island whose input is, byte for byte,
// that of an island solved before gets that solution again instead of a
// second solve (cheese with its sharp edges as seams: 2.4 of its 4.5 s of
// island solves were such repeats).
//
// The key is everything the island's solve reads: its triangles, cut and
// input positions, its lowered constraints (the constraint indices by rank
// within the island, since leaving other constraints free renumbers them)
// and the options that steer the numerics. Only solutions of islands that
// finished while no other island had failed are kept (an island skips its
// mending once another has failed: IslandContext::map_unwanted).

#include <cstddef>
#include <list>
#include <mutex>
#include <string>
#include <unordered_map>

#include "cuv/islands.h"
#include "cuv/lower_constraints.h"
#include "cuv/options.h"
#include "cuv/solve_island.h"

namespace cuv {

// What an island's solve depends on, as bytes.
std::string island_key(const Island& island, const MatX3d& vertices, const IslandConstraints& constraints,
                       const Options& options);

class IslandCache {
 public:
  // Keys and solutions held past this are dropped, the oldest first.
  explicit IslandCache(size_t byte_budget = size_t(512) << 20) : budget_(byte_budget) {}

  // The solution kept for `key` (its timings and profile emptied: no solve
  // ran), or false.
  bool find(const std::string& key, IslandSolution& out);
  void keep(std::string key, const IslandSolution& solution);

  size_t reused() const { return reused_; }  // solutions handed out again, in all
  size_t size() const;                       // solutions held
  size_t bytes() const;                      // of keys and solutions held

 private:
  struct Entry {
    std::string key;
    IslandSolution solution;
    size_t bytes = 0;
  };
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // the oldest first
  std::unordered_map<std::string_view, std::list<Entry>::iterator> index_;
  size_t budget_, bytes_ = 0, reused_ = 0;
};

}  // namespace cuv
