#include "cuv/tutte.h"

#include <cmath>

#include "cuv/linalg/sparse_cholesky.h"

namespace cuv {

MatX2d tutte_embedding(const TriMesh& mesh, const Topology& topology) {
  const int n = static_cast<int>(mesh.n_vertices());
  const auto& outer = topology.loops[topology.outer_loop];
  // outer loop vertices on the circle, by arc length
  std::vector<int> on_circle(n, 0);
  MatX2d uv = MatX2d::Zero(n, 2);
  double total = 0;
  for (auto h : outer) total += mesh.calc_edge_length(h);
  double run = 0;
  for (auto h : outer) {  // boundary halfedges run clockwise around the surface: reverse
    const double a = -2 * M_PI * run / total;
    const int v = mesh.from_vertex_handle(h).idx();
    uv.row(v) << std::cos(a), std::sin(a);
    on_circle[v] = 1;
    run += mesh.calc_edge_length(h);
  }
  // unknowns: inner vertices, then one virtual vertex per hole
  std::vector<int> index(n, -1);
  int m = 0;
  for (int v = 0; v < n; ++v)
    if (!on_circle[v]) index[v] = m++;
  std::vector<int> hole_vertex;
  for (size_t l = 0; l < topology.loops.size(); ++l)
    hole_vertex.push_back(static_cast<int>(l) == topology.outer_loop ? -1 : m++);

  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 2);
  auto spring = [&](int a, int b, double w) {  // a, b: unknown index or -1 - vertex
    auto add = [&](int p, int q) {
      if (p < 0) return;
      triplets.emplace_back(p, p, w);
      if (q >= 0) {
        if (p > q) triplets.emplace_back(p, q, -w);
      } else {
        rhs.row(p) += w * uv.row(-1 - q);
      }
    };
    add(a, b);
    add(b, a);
  };
  auto unknown = [&](int v) { return index[v] >= 0 ? index[v] : -1 - v; };
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    spring(unknown(mesh.from_vertex_handle(h).idx()), unknown(mesh.to_vertex_handle(h).idx()), 1.0);
  }
  for (size_t l = 0; l < topology.loops.size(); ++l)
    if (hole_vertex[l] >= 0)
      for (auto h : topology.loops[l]) spring(hole_vertex[l], unknown(mesh.from_vertex_handle(h).idx()), 1.0);

  if (m > 0) {
    Eigen::SparseMatrix<double> L(m, m);
    L.setFromTriplets(triplets.begin(), triplets.end());
    SparseCholesky cholesky("Tutte embedding");
    cholesky.factorize(L);
    const Eigen::MatrixXd x = cholesky.solve(rhs);
    for (int v = 0; v < n; ++v)
      if (index[v] >= 0) uv.row(v) = x.row(index[v]);
  }
  return uv;
}

}  // namespace cuv
