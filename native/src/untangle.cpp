#include "cuv/untangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "cuv/cancel.h"
#include "cuv/linalg/lagged_cholesky.h"
#include "cuv/metrics.h"
#include "cuv/step_setup.h"
#include "cuv/step_system.h"
#include "cuv/untangle_energy.h"

namespace cuv {

namespace {

struct State {
  const std::vector<FaceGeometry>& faces;
  int n;
  std::vector<double> weight;  // per face: its area, floored (see face_weights), over the sum
  Eigen::VectorXd alpha_weight;  // barrier w (a + 1/a) per scale: a line may not turn back
  double energy(const Eigen::VectorXd& x, double eps) const {
    double e = 0;
    for (size_t f = 0; f < faces.size(); ++f)
      e += weight[f] * untangle_energy(jacobian(faces[f], x), eps, nullptr, nullptr);
    for (Eigen::Index a = 0; a < alpha_weight.size(); ++a) {
      const double v = x(2 * n + a);
      if (!(v > 0)) return std::numeric_limits<double>::infinity();
      e += alpha_weight(a) * (v + 1 / v);
    }
    return e;
  }
  Eigen::Matrix2d jacobian(const FaceGeometry& d, const Eigen::VectorXd& x) const {
    Eigen::Matrix<double, 3, 2> X;
    for (int k = 0; k < 3; ++k) X.row(k) << x(d.v[k]), x(n + d.v[k]);
    return (d.G * X).transpose();
  }
  double min_det(const Eigen::VectorXd& x) const {
    double m = std::numeric_limits<double>::infinity();
    for (const FaceGeometry& d : faces) m = std::min(m, jacobian(d, x).determinant());
    return m;
  }
};

// Area weights, each at least a tenth of the mean: a sliver (a 179.9 degree
// triangle, area 1e-6 of the mean, on mannequin-devil) weighed by its area
// alone adds almost nothing to the energy, and the untangling stalled with it
// inverted; the floor makes every inverted face count.
std::vector<double> face_weights(const std::vector<FaceGeometry>& faces) {
  double total = 0;
  for (const FaceGeometry& d : faces) total += d.area;
  const double floor = 0.1 * total / std::max<size_t>(faces.size(), 1);
  std::vector<double> w(faces.size());
  double sum = 0;
  for (size_t f = 0; f < faces.size(); ++f) sum += w[f] = std::max(faces[f].area, floor);
  for (double& x : w) x /= sum;
  return w;
}

MatX2d to_uv(const Eigen::VectorXd& x, int n) {
  MatX2d uv(n, 2);
  uv.col(0) = x.head(n);
  uv.col(1) = x.segment(n, n);
  return uv;
}

}  // namespace

UntangleResult untangle(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                        const MatX2d& start, int max_iterations) {
  return untangle(face_geometry(mesh, frames), static_cast<int>(mesh.n_vertices()), rows, start,
                  max_iterations, nullptr);
}

UntangleResult untangle(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows,
                        const MatX2d& start, int max_iterations, const std::vector<double>* min_det,
                        UntangleSchedule* schedule) {
  // faces below their least Jacobian determinant (0: inverted faces)
  auto is_short = [&](const Eigen::VectorXd& xx, size_t f) {
    Eigen::Matrix<double, 3, 2> X;
    for (int k = 0; k < 3; ++k) X.row(k) << xx(faces[f].v[k]), xx(n + faces[f].v[k]);
    return !((faces[f].G * X).determinant() > (min_det ? (*min_det)[f] : 0.0));
  };
  auto short_faces = [&](const Eigen::VectorXd& xx) {
    if (!min_det) return inverted_faces(faces, to_uv(xx, n));
    int count = 0;
    for (size_t f = 0; f < faces.size(); ++f) count += is_short(xx, f);
    return count;
  };
  UntangleSchedule defaults;
  UntangleSchedule& plan = schedule ? *schedule : defaults;
  plan.stopped = false;
  plan.short_faces.clear();
  const int s = rows.scales;
  UntangleResult out;
  plan.setup = setup_for(std::move(plan.setup), faces, n, rows);
  StepSetup& setup = *plan.setup;
  const RowProjector& projector = setup.projector;
  Eigen::VectorXd x = projector.feasible(start);
  if (s && !(x.tail(s).array() > 0).all()) {
    // some constrained edge would point backwards: keep every scale near 1
    // (the start brought to the rows by a similarity) and move the UVs
    RowProjector keep_scales(rows, 1e6);
    x.head(2 * n) << start.col(0), start.col(1);
    x.tail(s).setOnes();
    if (keep_scales.ok()) x = keep_scales.project(x, rows.d);
  }
  State state{faces, n, face_weights(faces), Eigen::VectorXd::Zero(s)};
  if (s) {  // each scale weighs as much as one face per row it carries
    const Eigen::SparseMatrix<double> Ca = rows.C.rightCols(s);
    for (int a = 0; a < s; ++a) state.alpha_weight(a) = 0.5 * Ca.col(a).nonZeros() / faces.size();
  }

  auto done = [&](const Eigen::VectorXd& xx) {
    if ((xx.tail(s).array() <= 0).any()) return false;
    return short_faces(xx) == 0;
  };
  out.flipped_start = out.flipped_best = short_faces(x);
  if (!(x.tail(s).array() > 0).all() || !projector.ok()) {
    out.uv = to_uv(x, n);
    out.alpha = x.tail(s);
    out.violation = projector.violation(x);
    return out;
  }

  FaceSystem& system = setup.system;
  StepSystem& step = setup.step;
  if (!setup.solver) setup.solver = std::make_shared<LaggedCholesky>("untangling", kStepSolves);
  LaggedCholesky& solver = *setup.solver;
  double mindet = state.min_det(x);
  double eps = plan.eps > 0 ? plan.eps : std::sqrt(1e-20 + 0.04 * std::pow(std::min(mindet, 0.0), 2));
  const Eigen::VectorXd zero_target = Eigen::VectorXd::Zero(rows.C.rows());
  // stalled: the count of inverted faces has not beaten its best for plan.patience iterations
  // (or the stuck or right patience, as faces have come right or not)
  int best_flipped = out.flipped_start;
  int since_best = 0;
  const int stop_at = std::max(plan.stop_at, plan.stop_share > 0 ? out.flipped_start / plan.stop_share : 0);
  auto stalled = [&] {
    const bool none_right = best_flipped >= out.flipped_start;
    return since_best >= plan.patience ||
           since_best >= (none_right ? plan.stuck_patience : plan.right_patience);
  };
  for (int it = 0; it < max_iterations && !done(x) && !stalled(); ++it) {
    poll_cancel();  // between iterations: the solve may be cancelled
    // gradient and PSD Hessian
    Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
    system.zero();
    double energy = 0;
    for (size_t f = 0; f < faces.size(); ++f) {
      const FaceGeometry& d = faces[f];
      Eigen::Vector4d gJ;
      Eigen::Matrix4d HJ;
      const double w = state.weight[f];
      energy += w * untangle_energy(state.jacobian(d, x), eps, &gJ, &HJ);
      Eigen::Matrix<double, 4, 6> Dm = Eigen::Matrix<double, 4, 6>::Zero();
      Dm.block<2, 3>(0, 0) = d.G;
      Dm.block<2, 3>(2, 3) = d.G;
      const Eigen::Matrix<double, 6, 1> gf = w * Dm.transpose() * gJ;
      const Eigen::Matrix<double, 6, 6> Hf = w * Dm.transpose() * HJ * Dm;
      const auto dof = face_dofs(d, n);
      for (int k = 0; k < 6; ++k) g(dof[k]) += gf(k);
      system.add_face(static_cast<int>(f), Hf);
    }
    for (int a = 0; a < s; ++a) {
      const double v = x(2 * n + a), w = state.alpha_weight(a);
      energy += w * (v + 1 / v);
      g(2 * n + a) += w * (1 - 1 / (v * v));
      system.add_diagonal(2 * n + a, 2 * w / (v * v * v));
    }
    const double scale = system.max_diagonal();
    system.add_diagonal(1e-8 * scale);
    const double rho = 1e4 * scale;
    // Newton step restricted to C dx = 0 (augmented Lagrangian over the
    // free unknowns, then exact projection)
    Eigen::VectorXd dx;
    if (!step.solve(solver, system, -g, rho, dx)) break;
    dx = projector.project(dx, zero_target);
    // line search: Armijo on the smooth energy, alphas kept positive
    double t = 1;
    for (int a = 0; a < s; ++a)
      if (dx(2 * n + a) < 0) t = std::min(t, -0.9 * x(2 * n + a) / dx(2 * n + a));
    const double slope = g.dot(dx);
    Eigen::VectorXd trial = x;
    double trial_energy = energy;
    bool moved = false;
    for (int k = 0; k < 40; ++k, t *= 0.5) {
      trial = x + t * dx;
      trial_energy = state.energy(trial, eps);
      if (trial_energy <= energy + 1e-4 * t * std::min(slope, 0.0)) {
        moved = true;
        break;
      }
    }
    out.iterations = it + 1;
    if (!moved) break;
    x = trial;
    // Garanzha et al.'s rule for eps
    mindet = state.min_det(x);
    const double sigma = std::max(1 - trial_energy / energy, 0.1);
    const double mu = (1 - sigma) * untangle_chi(mindet, eps);
    eps = mindet < mu ? 2 * std::sqrt(mu * (mu - mindet)) : 1e-10;
    const int now_flipped = short_faces(x);
    if (now_flipped < best_flipped) {
      best_flipped = now_flipped;
      since_best = 0;
    } else {
      ++since_best;
    }
    if (now_flipped > 0 && now_flipped <= stop_at && t == 1) {
      plan.stopped = true;
      for (size_t f = 0; f < faces.size(); ++f)
        if (is_short(x, f)) plan.short_faces.push_back(static_cast<int>(f));
      break;
    }
  }
  plan.eps = eps;
  out.flipped_best = best_flipped;
  out.uv = to_uv(x, n);
  out.alpha = x.tail(s);
  out.violation = projector.violation(x);
  out.success = done(x) && out.violation < 1e-10;
  return out;
}

}  // namespace cuv

