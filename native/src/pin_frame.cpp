#include "cuv/pin_frame.h"

#include <cmath>
#include <complex>
#include <queue>
#include <unordered_map>

#include "cuv/edge_rows.h"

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

// Where the group's edges put each vertex they touch: the edge targets
// summed breadth first from a first vertex of each connected piece of the
// group, so that b - a in UV (up to the scales) is offset(b) - offset(a)
// for two vertices of one piece. A line's edges all point one way, so that
// holds whatever each edge's own scale.
struct GroupOffset {
  int piece;
  Eigen::Vector2d offset;
};
std::unordered_map<int, GroupOffset> group_offsets(const TriMesh& mesh, const LocalFrames& frames,
                                                   const std::vector<double>& theta, const EdgeGroup& group) {
  std::unordered_map<int, std::vector<std::pair<int, Eigen::Vector2d>>> next;
  for (size_t k = 0; k < group.halfedges.size(); ++k) {
    const auto h = group.halfedges[k];
    const Eigen::Vector2d t = edge_target(mesh, frames, theta, group, k);
    const int i = mesh.from_vertex_handle(h).idx(), j = mesh.to_vertex_handle(h).idx();
    next[i].push_back({j, t});
    next[j].push_back({i, -t});
  }
  std::unordered_map<int, GroupOffset> at;
  int pieces = 0;
  for (auto h : group.halfedges) {
    const int a = mesh.from_vertex_handle(h).idx();
    if (!at.emplace(a, GroupOffset{pieces, Eigen::Vector2d::Zero()}).second) continue;
    std::queue<int> queue;
    queue.push(a);
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop();
      for (const auto& [w, t] : next[v])
        if (at.emplace(w, GroupOffset{pieces, at[v].offset + t}).second) queue.push(w);
    }
    ++pieces;
  }
  return at;
}

}  // namespace

std::optional<double> turn_to_pinned_edges(const TriMesh& mesh, const LocalFrames& frames,
                                           const std::vector<double>& theta,
                                           const IslandConstraints& constraints) {
  std::optional<double> turn;
  double farthest = 0;
  for (const EdgeGroup& group : constraints.groups) {
    const std::unordered_map<int, GroupOffset> at = group_offsets(mesh, frames, theta, group);
    std::vector<const PinTarget*> on;  // the pins on the group
    for (const PinTarget& p : constraints.pins)
      if (at.count(p.vertex)) on.push_back(&p);
    for (size_t i = 0; i < on.size(); ++i)
      for (size_t j = i + 1; j < on.size(); ++j) {
        const GroupOffset &a = at.at(on[i]->vertex), &b = at.at(on[j]->vertex);
        const Eigen::Vector2d want = on[j]->uv - on[i]->uv;
        if (a.piece != b.piece || !(want.norm() > farthest)) continue;
        const Eigen::Vector2d now = b.offset - a.offset;
        if (!(now.norm() > 0)) continue;
        turn = std::atan2(now.x() * want.y() - now.y() * want.x(), now.dot(want));
        farthest = want.norm();
      }
  }
  return turn;
}

}  // namespace cuv
