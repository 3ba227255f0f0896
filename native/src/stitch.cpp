#include "cuv/stitch.h"

#include <cmath>
#include <set>

#include "cuv/errors.h"

namespace cuv {

Stitcher::Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta,
                   const IslandConstraints* constraints, bool use_pins)
    : mesh_(mesh), frames_(frames), theta_(std::move(theta)), cholesky_("step 2") {
  const int n = static_cast<int>(mesh.n_vertices());
  fixed_uv_ = MatX2d::Zero(n, 2);
  free_index_.assign(n, 0);
  if (use_pins && constraints && !constraints->pins.empty()) {
    for (const PinTarget& p : constraints->pins) {
      free_index_[p.vertex] = -1;
      fixed_uv_.row(p.vertex) = p.uv.transpose();
    }
  } else {
    free_index_[0] = -1;  // gauge: vertex 0 at the origin
  }
  for (int& i : free_index_)
    if (i == 0) i = n_free_++;
  if (constraints) build_constraint_rows(*constraints);
}

void Stitcher::build_constraint_rows(const IslandConstraints& constraints) {
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> d;
  const int u0 = 0, v0 = n_free_, a0 = 2 * n_free_;
  for (const EdgeGroup& g : constraints.groups) {
    for (size_t k = 0; k < g.halfedges.size(); ++k) {
      const auto h = g.halfedges[k];
      const int alpha = a0 + n_alpha_ + (g.alpha_per_edge ? static_cast<int>(k) : 0);
      const double length = g.factor[k] * mesh_.calc_edge_length(h);
      const double dir = uv_direction(mesh_, frames_, theta_, h);
      const Eigen::Vector2d t(length * std::cos(dir), length * std::sin(dir));
      const int i = mesh_.from_vertex_handle(h).idx(), j = mesh_.to_vertex_handle(h).idx();
      for (int axis = 0; axis < 2; ++axis) {  // u_j - u_i - alpha t = 0
        const int row = static_cast<int>(d.size());
        const int base = axis == 0 ? u0 : v0;
        double rhs = 0;
        if (free_index_[j] >= 0) triplets.emplace_back(row, base + free_index_[j], 1.0);
        else rhs -= fixed_uv_(j, axis);
        if (free_index_[i] >= 0) triplets.emplace_back(row, base + free_index_[i], -1.0);
        else rhs += fixed_uv_(i, axis);
        triplets.emplace_back(row, alpha, -t(axis));
        d.push_back(rhs);
        row_owner_.push_back(g.owner);
      }
    }
    n_alpha_ += g.alpha_per_edge ? static_cast<int>(g.halfedges.size()) : 1;
  }
  C_.resize(static_cast<Eigen::Index>(d.size()), a0 + n_alpha_);
  C_.setFromTriplets(triplets.begin(), triplets.end());
  d_ = Eigen::Map<Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
}

// Lower triangle of the weighted cotangent Laplacian over the free vertices,
// once per block (1: shared by u and v; 2: u block then v block), and its
// right-hand side (rotated frames, fixed vertices moved over).
void Stitcher::assemble_laplacian(const std::vector<double>& face_weight, int blocks,
                                  std::vector<Eigen::Triplet<double>>& triplets,
                                  Eigen::MatrixXd& rhs) const {
  for (auto f : mesh_.faces()) {
    const auto& c = frames_.corner[f.idx()];
    const Eigen::Rotation2D<double> R(theta_[f.idx()]);
    for (int k = 0; k < 3; ++k) {
      const auto h = face_halfedge(mesh_, f, k);
      const int vi = mesh_.from_vertex_handle(h).idx(), vj = mesh_.to_vertex_handle(h).idx();
      const int i = free_index_[vi], j = free_index_[vj];
      const double w = face_weight[f.idx()] * frames_.cot[f.idx()][k];
      const Eigen::Vector2d target = R * (c[(k + 1) % 3] - c[k]);
      // 1/2 w |u_j - u_i - target|^2: its normal equations on i and j
      for (int axis = 0; axis < 2; ++axis) {
        const int col = blocks == 1 ? axis : 0;
        const int offset = blocks == 1 ? 0 : axis * n_free_;
        if (i >= 0) {
          rhs(offset + i, col) -= w * target(axis);
          if (j < 0) rhs(offset + i, col) += w * fixed_uv_(vj, axis);
        }
        if (j >= 0) {
          rhs(offset + j, col) += w * target(axis);
          if (i < 0) rhs(offset + j, col) += w * fixed_uv_(vi, axis);
        }
        if (blocks == 1 && axis == 1) continue;  // one matrix for both coordinates
        if (i >= 0) triplets.emplace_back(offset + i, offset + i, w);
        if (j >= 0) triplets.emplace_back(offset + j, offset + j, w);
        if (i >= 0 && j >= 0) triplets.emplace_back(offset + std::max(i, j), offset + std::min(i, j), -w);
      }
    }
  }
}

StitchResult Stitcher::solve(const std::vector<double>& face_weight,
                             const std::vector<double>& scale_weight) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(12 * mesh_.n_faces() + n_alpha_);
  if (C_.rows() == 0) {  // u and v decouple: one matrix, two right-hand sides
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n_free_, 2);
    assemble_laplacian(face_weight, 1, triplets, rhs);
    Eigen::SparseMatrix<double> L(n_free_, n_free_);
    L.setFromTriplets(triplets.begin(), triplets.end());
    cholesky_.factorize(L);
    const Eigen::MatrixXd x = cholesky_.solve(rhs);
    return expand(x.col(0), x.col(1), Eigen::VectorXd());
  }

  const int n = 2 * n_free_ + n_alpha_;
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n, 1);
  assemble_laplacian(face_weight, 2, triplets, f);
  for (int a = 0; a < n_alpha_; ++a) {
    triplets.emplace_back(2 * n_free_ + a, 2 * n_free_ + a, scale_weight[a]);
    f(2 * n_free_ + a) = scale_weight[a];  // W (alpha - 1)^2 prefers alpha = 1
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  // rho large against H's diagonal: the multiplier converges in a few solves.
  const double rho = 1e4 * H.diagonal().cwiseAbs().maxCoeff();
  const Eigen::SparseMatrix<double> Ct = C_.transpose();
  const Eigen::SparseMatrix<double> M = H + rho * Eigen::SparseMatrix<double>(Ct * C_);
  cholesky_.factorize(M);

  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(C_.rows()), x;
  const double tolerance = 1e-13 * (1 + d_.cwiseAbs().maxCoeff());
  double violation = 0;
  for (int it = 0; it < 100; ++it) {
    x = cholesky_.solve(f.col(0) + Ct * (rho * d_ - lambda));
    const Eigen::VectorXd r = C_ * x - d_;
    violation = r.cwiseAbs().maxCoeff();
    if (violation < tolerance) break;
    lambda += rho * r;
  }
  if (!(violation < 1e3 * tolerance)) {
    // the edge equations contradict each other (or the pins): name the owners
    const Eigen::VectorXd r = C_ * x - d_;
    std::set<int> owners;
    for (Eigen::Index i = 0; i < r.size(); ++i)
      if (std::abs(r(i)) > 1e-3 * violation) owners.insert(row_owner_[i]);
    std::string list;
    for (int o : owners) list += (list.empty() ? "" : ", ") + std::to_string(o);
    throw InputError("constraints " + list + " cannot all hold in the plane (their edges miss by " +
                     std::to_string(violation) + " of the island's size)");
  }
  return expand(x.segment(0, n_free_), x.segment(n_free_, n_free_), x.tail(n_alpha_));
}

StitchResult Stitcher::expand(const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                              Eigen::VectorXd alpha) const {
  StitchResult out;
  out.uv = fixed_uv_;
  for (size_t i = 0; i < free_index_.size(); ++i)
    if (free_index_[i] >= 0) out.uv.row(i) << u(free_index_[i]), v(free_index_[i]);
  out.alpha = std::move(alpha);
  return out;
}

}  // namespace cuv
