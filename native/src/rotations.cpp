#include "cuv/rotations.h"

#include <cmath>
#include <map>

#include "cuv/errors.h"
#include "cuv/linalg/sparse_qr.h"

namespace cuv {
namespace {

using Halfedge = TriMesh::HalfedgeHandle;

// Corner index of from_vertex(h) in face(h).
int corner_index(const TriMesh& mesh, Halfedge h) {
  const auto f = mesh.face_handle(h);
  for (int k = 0; k < 3; ++k)
    if (face_halfedge(mesh, f, k) == h) return k;
  return -1;
}

// One row under construction: coefficients per unknown and a right-hand side.
struct Row {
  std::map<int, double> coeff;
  double rhs = 0;
};

// Walks the faces around from_vertex(start) counter-clockwise, starting in
// face(start): adds every corner angle at the vertex to `angle_sum` and the
// signed w of every edge crossed to `row`, until the walk returns to start
// or reaches the boundary.
void walk_fan(const TriMesh& mesh, const LocalFrames& frames, const std::vector<int>& unknown,
              Halfedge start, double& angle_sum, Row& row) {
  Halfedge h = start;
  do {
    angle_sum += frames.angle[mesh.face_handle(h).idx()][corner_index(mesh, h)];
    const Halfedge x = mesh.prev_halfedge_handle(h);  // the edge to cross next
    const Halfedge next = mesh.opposite_halfedge_handle(x);
    if (mesh.is_boundary(next)) return;
    const int col = unknown[mesh.edge_handle(x).idx()];
    if (col >= 0) row.coeff[col] += crossing_sign(mesh, x);
    h = next;
  } while (h != start);
}

}  // namespace

double crossing_sign(const TriMesh& mesh, TriMesh::HalfedgeHandle h) {
  return mesh.halfedge_handle(mesh.edge_handle(h), 0) == h ? 1.0 : -1.0;
}

RotationSystem build_rotation_system(const TriMesh& mesh, const LocalFrames& frames,
                                     const Topology& topology) {
  RotationSystem sys;
  sys.unknown_of_edge.assign(mesh.n_edges(), -1);
  int n_unknowns = 0;
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e)) sys.unknown_of_edge[e.idx()] = n_unknowns++;

  std::vector<Row> rows;
  for (auto v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    Row row;
    double angle_sum = 0;
    walk_fan(mesh, frames, sys.unknown_of_edge, mesh.halfedge_handle(v), angle_sum, row);
    row.rhs = 2 * M_PI - angle_sum;
    rows.push_back(std::move(row));
    sys.row_names.push_back("vertex " + std::to_string(v.idx()));
  }
  for (size_t l = 0; l < topology.loops.size(); ++l) {
    if (static_cast<int>(l) == topology.outer_loop) continue;
    Row row;
    double angle_sum = 0;
    for (Halfedge hb : topology.loops[l]) {
      // hb runs along the hole into its to_vertex; the surface starts at opposite(hb).
      walk_fan(mesh, frames, sys.unknown_of_edge, mesh.opposite_halfedge_handle(hb), angle_sum,
               row);
    }
    const double n = static_cast<double>(topology.loops[l].size());
    row.rhs = (n + 2) * M_PI - angle_sum;  // sum (pi - theta_v) = -2 pi
    rows.push_back(std::move(row));
    sys.row_names.push_back("hole " + std::to_string(l));
  }

  std::vector<Eigen::Triplet<double>> triplets;
  sys.b.resize(static_cast<Eigen::Index>(rows.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (const auto& [col, c] : rows[r].coeff)
      if (c != 0) triplets.emplace_back(static_cast<int>(r), col, c);
    sys.b(static_cast<Eigen::Index>(r)) = rows[r].rhs;
  }
  sys.A.resize(static_cast<Eigen::Index>(rows.size()), n_unknowns);
  sys.A.setFromTriplets(triplets.begin(), triplets.end());
  return sys;
}

std::vector<double> solve_rotations(const RotationSystem& sys, const std::string& where) {
  std::vector<double> w(sys.unknown_of_edge.size(), 0.0);
  if (sys.A.rows() == 0) return w;
  const Eigen::VectorXd x = min_norm_solve(sys.A, sys.b, "step 1 of " + where);
  const Eigen::VectorXd r = sys.A * x - sys.b;
  Eigen::Index worst = 0;
  const double residual = r.cwiseAbs().maxCoeff(&worst);
  if (!(residual < 1e-8)) {
    throw SolverError("step 1 of " + where + ": the rotation rows cannot all hold (" +
                      sys.row_names[worst] + " misses by " + std::to_string(residual) + " rad)");
  }
  for (size_t e = 0; e < w.size(); ++e)
    if (sys.unknown_of_edge[e] >= 0) w[e] = x(sys.unknown_of_edge[e]);
  return w;
}

}  // namespace cuv
