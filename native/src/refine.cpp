#include "cuv/refine.h"

#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/LU>
#include <Eigen/QR>

#include "cuv/cancel.h"
#include "cuv/linalg/lagged_cholesky.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/row_projector.h"
#include "cuv/step_setup.h"

namespace cuv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double face_energy(const Eigen::Matrix2d& J) {
  const double det = J.determinant();
  if (!(det > 0)) return kInf;
  return J.squaredNorm() * (1 + 1 / (det * det));  // |J|^2 + |J^-1|^2 in 2D
}

// Closed-form signed SVD of a 2x2 matrix: J = Rot(phi) diag(s1, s2) Rot(theta),
// s1 >= |s2|, s2 < 0 exactly when det J < 0. The closest rotation is Rot(phi + theta).
struct Svd2 {
  double s1, s2, phi, rotation;
};
Svd2 svd2(const Eigen::Matrix2d& J) {
  const double E = 0.5 * (J(0, 0) + J(1, 1)), F = 0.5 * (J(0, 0) - J(1, 1));
  const double G = 0.5 * (J(1, 0) + J(0, 1)), H = 0.5 * (J(1, 0) - J(0, 1));
  const double Q = std::hypot(E, H), R = std::hypot(F, G);
  const double a1 = std::atan2(G, F), a2 = std::atan2(H, E);
  return {Q + R, Q - R, 0.5 * (a2 + a1), a2};
}

Eigen::Matrix2d rotation(double a) {
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

// Largest step along dir before some face's signed area reaches zero.
double max_flip_free_step(const std::vector<FaceGeometry>& faces, const MatX2d& uv, const MatX2d& dir) {
  double best = kInf;
  for (const FaceGeometry& d : faces) {
    const Eigen::Vector2d a = uv.row(d.v[1]) - uv.row(d.v[0]), b = uv.row(d.v[2]) - uv.row(d.v[0]);
    const Eigen::Vector2d da = dir.row(d.v[1]) - dir.row(d.v[0]), db = dir.row(d.v[2]) - dir.row(d.v[0]);
    auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - p.y() * q.x(); };
    // area(t) = c0 + c1 t + c2 t^2
    const double c0 = cross(a, b), c1 = cross(a, db) + cross(da, b), c2 = cross(da, db);
    double t = kInf;
    if (std::abs(c2) < 1e-300) {
      if (c1 < 0) t = -c0 / c1;
    } else {
      const double disc = c1 * c1 - 4 * c2 * c0;
      if (disc >= 0) {
        const double s = std::sqrt(disc);
        for (double r : {(-c1 - s) / (2 * c2), (-c1 + s) / (2 * c2)})
          if (r > 0) t = std::min(t, r);
      }
    }
    best = std::min(best, t);
  }
  return best;
}

// The SLIM proxy's Newton steps, H dx = b - H x0 for the proxy sum 1/2
// x^T H x - b^T x (H: the system's matrix). From a map that satisfies the
// rows (every repair patch; the island after the repair) the steps keep
// C dx = 0 as the untangling's do: over the unknowns a row does not hold
// alone (step_system.h), the other rows by an augmented Lagrangian, then
// exactly by the projection. A patch's few steps take the untangling's
// solver, and with it its rougher solves of large systems (kStepSolves);
// a refinement run to convergence factorises every matrix: rougher steps
// stopped it early (minimize_distortion, symmetric Dirichlet energy: man
// 11.4 -> 19.7, armadillo with its constraints 8.75 -> 9.16). From any
// other map, each step solves the whole system towards C x = d.
class ProxySteps {
 public:
  // setup: the faces' and rows' (step_setup.h), its solver the
  // untangling's if one ran on them (its analysis serves here too)
  ProxySteps(StepSetup& setup, const EdgeRows& rows)
      : system_(setup.system), step_(setup.step), rows_(rows), projector_(setup.projector),
        solver_(setup.solver) {}

  // false when the matrix is not positive definite
  bool within_rows(const Eigen::VectorXd& b, const Eigen::VectorXd& x0, Eigen::VectorXd& step) {
    if (!started_) {
      started_ = true;
      if (solver_)  // (made for this setup's step)
        solver_->refresh();  // (its last factor is another energy's)
      else
        solver_ = std::make_shared<LaggedCholesky>("refinement", LaggedCholesky::Settings{});  // exact
    }
    const Eigen::VectorXd rhs = b - system_.matrix().selfadjointView<Eigen::Lower>() * x0;
    if (!step_.solve(*solver_, system_, rhs, 1e4 * system_.max_diagonal(), step)) return false;
    if (projector_.ok()) step = projector_.project(step, rows_.d - rows_.C * x0);
    return true;
  }

  void towards_rows(const Eigen::VectorXd& b, const Eigen::VectorXd& x0, Eigen::VectorXd& step) {
    const double rho = 1e4 * system_.max_diagonal();
    system_.add_CtC(rho);
    if (!whole_) whole_ = std::make_unique<SparseCholesky>("refinement");
    whole_->factorize(system_.matrix());
    // augmented Lagrangian: the proxy minimiser with C x = d to round-off
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows_.C.rows()), x = x0;
    for (int k = 0; k < 50; ++k) {
      x = whole_->solve(b + rows_.C.transpose() * (rho * rows_.d - lambda));
      const Eigen::VectorXd r = rows_.C * x - rows_.d;
      if (r.cwiseAbs().maxCoeff() < 1e-14) break;
      lambda += rho * r;
    }
    step = x - x0;
  }

 private:
  FaceSystem& system_;
  StepSystem& step_;
  const EdgeRows& rows_;
  const RowProjector& projector_;
  std::shared_ptr<LaggedCholesky> solver_;
  bool started_ = false;  // within_rows has chosen its solver
  std::unique_ptr<SparseCholesky> whole_;
};

}  // namespace

double symmetric_dirichlet(const std::vector<FaceGeometry>& faces, const MatX2d& uv) {
  double e = 0, a = 0;
  for (const FaceGeometry& d : faces) {
    e += d.area * face_energy(face_jacobian(d, uv));
    a += d.area;
  }
  return e / a;
}

MatX2d fit_to_rows(const EdgeRows& rows, const MatX2d& uv) {
  const int n = static_cast<int>(uv.rows()), size = 2 * n + rows.scales;
  if (rows.C.rows() == 0) return uv;
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(size, 4);
  basis.col(0) << uv.col(0), uv.col(1), Eigen::VectorXd::Zero(rows.scales);
  basis.col(1) << -uv.col(1), uv.col(0), Eigen::VectorXd::Zero(rows.scales);
  basis.col(2).head(n).setOnes();
  basis.col(3).segment(n, n).setOnes();
  Eigen::VectorXd ones = Eigen::VectorXd::Zero(size);
  ones.tail(rows.scales).setOnes();
  const Eigen::MatrixXd A = rows.C * basis;
  const Eigen::VectorXd rhs = rows.d - rows.C * ones;
  const Eigen::Vector4d p = A.colPivHouseholderQr().solve(rhs);
  if (!p.allFinite() || std::hypot(p(0), p(1)) == 0) return uv;
  MatX2d out(n, 2);
  out.col(0) = p(0) * uv.col(0) - p(1) * uv.col(1);
  out.col(1) = p(1) * uv.col(0) + p(0) * uv.col(1);
  out.col(0).array() += p(2);
  out.col(1).array() += p(3);
  return out;
}

RefineResult refine_flip_free(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations, double tolerance) {
  return refine_flip_free(face_geometry(mesh, frames), static_cast<int>(mesh.n_vertices()), rows,
                          start, max_iterations, tolerance);
}

RefineResult refine_flip_free(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations, double tolerance,
                              std::shared_ptr<StepSetup> setup) {
  const int size = 2 * n + rows.scales;
  RefineResult out;
  setup = setup_for(std::move(setup), faces, n, rows);
  const RowProjector& projector = setup->projector;
  // a start that satisfies the rows keeps its scales; any other is first
  // brought as close to them as a similarity can (scales at 1)
  Eigen::VectorXd x0 = projector.with_alpha(start);
  out.uv = start;
  if (!(projector.violation(x0) < 1e-10 && (x0.tail(rows.scales).array() > 0).all())) {
    out.uv = fit_to_rows(rows, start);
    x0.head(n) = out.uv.col(0);
    x0.segment(n, n) = out.uv.col(1);
    x0.tail(rows.scales).setOnes();
  }
  Eigen::VectorXd alpha = x0.tail(rows.scales);
  out.energy_start = symmetric_dirichlet(faces, out.uv);
  if (!std::isfinite(out.energy_start)) return out;  // the start must be flip-free

  FaceSystem& system = setup->system;
  ProxySteps steps(*setup, rows);
  auto stack = [&](const MatX2d& uv, const Eigen::VectorXd& a) {
    Eigen::VectorXd x(size);
    x << uv.col(0), uv.col(1), a;
    return x;
  };
  double energy = out.energy_start;
  for (int it = 0; it < max_iterations; ++it) {
    poll_cancel();  // between iterations: the solve may be cancelled
    // SLIM proxy: sum_t A_t |W_t (J_t - R_t)|^2, W from the singular values
    system.zero();
    Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
    for (size_t f = 0; f < faces.size(); ++f) {
      const FaceGeometry& d = faces[f];
      const Svd2 svd = svd2(face_jacobian(d, out.uv));
      const Eigen::Matrix2d U = rotation(svd.phi), R = rotation(svd.rotation);
      Eigen::Vector2d w2;
      const double s[2] = {std::abs(svd.s1), std::abs(svd.s2)};
      for (int i = 0; i < 2; ++i)
        w2(i) = std::abs(s[i] - 1) < 1e-8 ? 4.0 : (s[i] - std::pow(s[i], -3)) / (s[i] - 1);
      const Eigen::Matrix2d M = U * w2.asDiagonal() * U.transpose();
      const Eigen::Matrix3d GtG = d.G.transpose() * d.G;
      const Eigen::Matrix<double, 2, 3> MRG = M * R * d.G;
      Eigen::Matrix<double, 6, 6> Hf;
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) Hf.block<3, 3>(3 * p, 3 * q) = d.area * M(p, q) * GtG;
      system.add_face(static_cast<int>(f), Hf);
      for (int p = 0; p < 2; ++p)
        for (int i = 0; i < 3; ++i) b(p * n + d.v[i]) += d.area * MRG(p, i);
    }
    // a little proximal weight fixes the free rotation and translation, and
    // a weak pull of the scales towards 1 keeps them determined
    const double proximal = 1e-9 * system.max_diagonal();
    x0 = stack(out.uv, alpha);
    system.add_diagonal(proximal);
    b.head(2 * n) += proximal * x0.head(2 * n);
    b.tail(rows.scales).array() += proximal;
    const bool feasible = rows.C.rows() == 0 || projector.violation(x0) < 1e-12;
    Eigen::VectorXd step;
    if (!feasible)
      steps.towards_rows(b, x0, step);
    else if (!steps.within_rows(b, x0, step))
      break;  // (not positive definite: the map stays as it is)
    MatX2d dir(n, 2);
    dir.col(0) = step.segment(0, n);
    dir.col(1) = step.segment(n, n);
    const Eigen::VectorXd dalpha = step.tail(rows.scales);
    double t = std::min(1.0, 0.9 * max_flip_free_step(faces, out.uv, dir));
    for (int a = 0; a < rows.scales; ++a)  // no scale may reach zero (a line turned back)
      if (dalpha(a) < 0) t = std::min(t, -0.9 * alpha(a) / dalpha(a));
    // backtrack on the energy (with the constraints still short of holding,
    // any flip-free step toward them is progress)
    MatX2d trial;
    double trial_energy = kInf;
    for (int k = 0; k < 30; ++k, t *= 0.5) {
      trial = out.uv + t * dir;
      trial_energy = symmetric_dirichlet(faces, trial);
      if (std::isfinite(trial_energy) && (!feasible || trial_energy <= energy)) break;
    }
    if (!std::isfinite(trial_energy) || (feasible && trial_energy > energy)) break;
    out.uv = trial;
    alpha += t * dalpha;
    out.iterations = it + 1;
    const double previous = energy;
    energy = trial_energy;
    if (feasible && previous - energy < tolerance * previous) break;
  }
  out.energy_end = energy;
  out.violation = projector.violation(stack(out.uv, alpha));
  out.success = std::isfinite(energy) && out.violation < 1e-10 && inverted_faces(faces, out.uv) == 0 &&
                (alpha.array() > 0).all();
  return out;
}

}  // namespace cuv
