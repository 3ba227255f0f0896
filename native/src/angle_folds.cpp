#include "cuv/angle_folds.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

namespace cuv {
namespace {

double turn_degrees(double x) {  // into [0, 360)
  const double r = std::fmod(x, 360.0);
  return r < 0 ? r + 360.0 : r;
}

}  // namespace

std::optional<AngleFold> find_angle_fold(const std::vector<AngleAtVertex>& angles) {
  std::map<std::pair<int, int>, std::vector<const AngleAtVertex*>> at;  // (island, vertex) -> its angles
  for (const AngleAtVertex& a : angles) at[{a.island, a.vertex}].push_back(&a);
  for (const auto& [where, list] : at) {
    struct Link {
      int other;
      double degrees;
      int owner;
    };
    std::map<int, std::vector<Link>> links;  // edge -> the angles from it
    for (const AngleAtVertex* a : list) {
      links[a->from].push_back({a->to, a->degrees, a->owner});
      links[a->to].push_back({a->from, -a->degrees, a->owner});
    }
    std::map<int, double> direction;  // edge -> its direction relative to its component's first edge
    for (const auto& [start, unused] : links) {
      if (direction.count(start)) continue;
      std::vector<int> component{start};
      std::set<int> owners;
      bool consistent = true;
      direction[start] = 0;
      std::queue<int> queue;
      queue.push(start);
      while (!queue.empty()) {
        const int e = queue.front();
        queue.pop();
        for (const Link& l : links[e]) {
          owners.insert(l.owner);
          const double want = direction[e] + l.degrees;
          const auto [it, fresh] = direction.emplace(l.other, want);
          if (fresh) {
            component.push_back(l.other);
            queue.push(l.other);
          } else if (std::abs(std::remainder(it->second - want, 360.0)) > 1e-9) {
            consistent = false;  // the angles contradict each other: step 1 names them
          }
        }
      }
      if (!consistent) continue;
      std::vector<double> turns;
      for (int e : component) turns.push_back(turn_degrees(direction[e]));
      std::sort(turns.begin(), turns.end());
      bool fold = turns.size() > 1 && turns.front() + 360.0 - turns.back() < 1e-9;
      for (size_t k = 1; k < turns.size(); ++k) fold = fold || turns[k] - turns[k - 1] < 1e-9;
      if (fold) return AngleFold{where.first, where.second, {owners.begin(), owners.end()}};
    }
  }
  return std::nullopt;
}

}  // namespace cuv
