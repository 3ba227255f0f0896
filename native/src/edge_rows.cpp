#include "cuv/edge_rows.h"

#include <cmath>

namespace cuv {

Eigen::Vector2d edge_target(const TriMesh& mesh, const LocalFrames& frames, const std::vector<double>& theta,
                            const EdgeGroup& group, size_t k) {
  const auto h = group.halfedges[k];
  const double length = group.factor[k] * mesh.calc_edge_length(h);
  const double dir = uv_direction(mesh, frames, theta, h);
  return {length * std::cos(dir), length * std::sin(dir)};
}

EdgeRows build_edge_rows(const TriMesh& mesh, const LocalFrames& frames,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         bool with_pins, LineScales lines) {
  const int n = static_cast<int>(mesh.n_vertices());
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> d;
  EdgeRows rows;
  for (const EdgeGroup& g : constraints.groups) {
    const bool per_edge = g.alpha_per_edge && lines == LineScales::per_edge;
    if (!per_edge) rows.sized.push_back(g.implied_squared_length);
    for (size_t k = 0; k < g.halfedges.size(); ++k) {
      const auto h = g.halfedges[k];
      const int alpha = 2 * n + rows.scales + (per_edge ? static_cast<int>(k) : 0);
      const Eigen::Vector2d t = edge_target(mesh, frames, theta, g, k);
      const double length = g.factor[k] * mesh.calc_edge_length(h);  // (|t| but for round-off)
      if (per_edge) rows.sized.push_back(0.0);
      rows.sized.back() += length * length;
      const int i = mesh.from_vertex_handle(h).idx(), j = mesh.to_vertex_handle(h).idx();
      for (int axis = 0; axis < 2; ++axis) {
        const int row = static_cast<int>(d.size());
        triplets.emplace_back(row, axis * n + j, 1.0);
        triplets.emplace_back(row, axis * n + i, -1.0);
        triplets.emplace_back(row, alpha, -t[axis]);
        d.push_back(0.0);
        rows.owner.push_back(g.owner);
      }
    }
    rows.scales += per_edge ? static_cast<int>(g.halfedges.size()) : 1;
  }
  if (with_pins) {
    for (const PinTarget& p : constraints.pins)
      for (int axis = 0; axis < 2; ++axis) {
        triplets.emplace_back(static_cast<int>(d.size()), axis * n + p.vertex, 1.0);
        d.push_back(p.uv(axis));
        rows.owner.push_back(p.owner);
      }
  }
  rows.C.resize(static_cast<Eigen::Index>(d.size()), 2 * n + rows.scales);
  rows.C.setFromTriplets(triplets.begin(), triplets.end());
  rows.d = Eigen::Map<Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  return rows;
}

}  // namespace cuv
