#include "cuv/pin_frame.h"

#include <cmath>
#include <complex>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace cuv {

PinFrame fit_pins(const MatX2d& uv, const std::vector<PinTarget>& pins, PinTurn turn) {
  using C = std::complex<double>;
  C cu, cp;
  for (const auto& p : pins) {
    cu += C(uv(p.vertex, 0), uv(p.vertex, 1));
    cp += C(p.uv.x(), p.uv.y());
  }
  cu /= double(pins.size());
  cp /= double(pins.size());
  C z;
  double spread = 0;
  for (const auto& p : pins) {
    const C from = C(uv(p.vertex, 0), uv(p.vertex, 1)) - cu;
    z += std::conj(from) * (C(p.uv.x(), p.uv.y()) - cp);
    spread += std::norm(from);
  }
  PinFrame frame;
  frame.centre = Eigen::Vector2d(cp.real(), cp.imag());
  const C similarity = z / spread;
  double scale = std::abs(similarity), angle = std::arg(similarity);
  if (turn == PinTurn::half) {
    scale = std::abs(similarity.real());
    angle = similarity.real() < 0 ? M_PI : 0.0;
  } else if (turn == PinTurn::none) {
    scale = similarity.real() > 0 ? similarity.real() : std::abs(similarity);
    angle = 0;
  }
  if (!(scale > 0) || !std::isfinite(scale)) return frame;  // (pins all in one place)
  frame.angle = angle;
  frame.scale = scale;
  return frame;
}

IslandConstraints in_pin_frame(const IslandConstraints& constraints, const PinFrame& frame) {
  IslandConstraints out = constraints;
  for (PinTarget& p : out.pins) p.uv = (p.uv - frame.centre) / frame.scale;
  return out;
}

namespace {

// The group's edge targets summed along its edges from vertex a to each
// vertex it reaches (breadth first): b - a in UV, up to the scales. A line's
// edges all point one way, so that holds whatever each edge's own scale.
std::unordered_map<int, Eigen::Vector2d> group_offsets(const TriMesh& mesh, const LocalFrames& frames,
                                                       const std::vector<double>& theta,
                                                       const EdgeGroup& group, int a) {
  std::unordered_map<int, std::vector<std::pair<int, Eigen::Vector2d>>> next;
  for (size_t k = 0; k < group.halfedges.size(); ++k) {
    const auto h = group.halfedges[k];
    const double length = group.factor[k] * mesh.calc_edge_length(h);
    const double dir = uv_direction(mesh, frames, theta, h);
    const Eigen::Vector2d t(length * std::cos(dir), length * std::sin(dir));
    const int i = mesh.from_vertex_handle(h).idx(), j = mesh.to_vertex_handle(h).idx();
    next[i].push_back({j, t});
    next[j].push_back({i, -t});
  }
  std::unordered_map<int, Eigen::Vector2d> offset{{a, Eigen::Vector2d::Zero()}};
  std::queue<int> queue;
  queue.push(a);
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop();
    for (const auto& [w, t] : next[v])
      if (offset.emplace(w, offset[v] + t).second) queue.push(w);
  }
  return offset;
}

}  // namespace

std::optional<double> turn_to_pinned_edges(const TriMesh& mesh, const LocalFrames& frames,
                                           const std::vector<double>& theta,
                                           const IslandConstraints& constraints) {
  std::optional<double> turn;
  double farthest = 0;
  for (const EdgeGroup& group : constraints.groups) {
    std::unordered_set<int> vertices;
    for (auto h : group.halfedges) {
      vertices.insert(mesh.from_vertex_handle(h).idx());
      vertices.insert(mesh.to_vertex_handle(h).idx());
    }
    std::vector<const PinTarget*> on;  // the pins on the group's vertices
    for (const PinTarget& p : constraints.pins)
      if (vertices.count(p.vertex)) on.push_back(&p);
    if (on.size() < 2) continue;
    // offsets from one pin give every pair's: b - a = offset(b) - offset(a)
    const std::unordered_map<int, Eigen::Vector2d> offset = group_offsets(mesh, frames, theta, group, on[0]->vertex);
    for (size_t i = 0; i < on.size(); ++i)
      for (size_t j = i + 1; j < on.size(); ++j) {
        const Eigen::Vector2d want = on[j]->uv - on[i]->uv;
        const auto a = offset.find(on[i]->vertex), b = offset.find(on[j]->vertex);
        if (!(want.norm() > farthest) || a == offset.end() || b == offset.end()) continue;
        const Eigen::Vector2d now = b->second - a->second;
        if (!(now.norm() > 0)) continue;
        turn = std::atan2(now.x() * want.y() - now.y() * want.x(), now.dot(want));
        farthest = want.norm();
      }
  }
  return turn;
}

}  // namespace cuv
