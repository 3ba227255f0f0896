#include "cuv/refine.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/metrics.h"
#include "cuv/tutte.h"

namespace cuv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Gradient operator of face f in its local frame: grad u = G [u0 u1 u2]^T.
Eigen::Matrix<double, 2, 3> gradient_operator(const LocalFrames& frames, int f) {
  const auto& c = frames.corner[f];
  Eigen::Matrix2d P;
  P << c[1] - c[0], c[2] - c[0];
  Eigen::Matrix<double, 2, 3> D;
  D << -1, 1, 0, -1, 0, 1;
  return P.transpose().inverse() * D;
}

struct FaceData {
  std::array<int, 3> v;
  Eigen::Matrix<double, 2, 3> G;
  double area;
};

std::vector<FaceData> face_data(const TriMesh& mesh, const LocalFrames& frames) {
  std::vector<FaceData> out(mesh.n_faces());
  for (auto f : mesh.faces()) {
    FaceData& d = out[f.idx()];
    for (int k = 0; k < 3; ++k) d.v[k] = mesh.from_vertex_handle(face_halfedge(mesh, f, k)).idx();
    d.G = gradient_operator(frames, f.idx());
    d.area = frames.area[f.idx()];
  }
  return out;
}

Eigen::Matrix2d jacobian(const FaceData& d, const MatX2d& uv) {
  Eigen::Matrix<double, 3, 2> X;
  for (int k = 0; k < 3; ++k) X.row(k) = uv.row(d.v[k]);
  return (d.G * X).transpose();  // rows: u, v; columns: x, y
}

double face_energy(const Eigen::Matrix2d& J) {
  const double det = J.determinant();
  if (!(det > 0)) return kInf;
  return J.squaredNorm() * (1 + 1 / (det * det));  // |J|^2 + |J^-1|^2 in 2D
}

double total_energy(const std::vector<FaceData>& faces, const MatX2d& uv) {
  double e = 0, a = 0;
  for (const FaceData& d : faces) {
    e += d.area * face_energy(jacobian(d, uv));
    a += d.area;
  }
  return e / a;
}

// Largest step along dir before some face's signed area reaches zero.
double max_flip_free_step(const std::vector<FaceData>& faces, const MatX2d& uv, const MatX2d& dir) {
  double best = kInf;
  for (const FaceData& d : faces) {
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

// The similarity of the start (rotation, scale, translation; scales at 1)
// that brings it closest to the constraint rows: a flip-free map stays
// flip-free, and the refinement has less far to go.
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

}  // namespace

double symmetric_dirichlet(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv) {
  return total_energy(face_data(mesh, frames), uv);
}

RefineResult refine_flip_free(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations) {
  const std::vector<FaceData> faces = face_data(mesh, frames);
  const int n = static_cast<int>(mesh.n_vertices()), size = 2 * n + rows.scales;
  RefineResult out;
  out.uv = fit_to_rows(rows, start);
  Eigen::VectorXd alpha = Eigen::VectorXd::Ones(rows.scales);
  out.energy_start = total_energy(faces, out.uv);
  if (!std::isfinite(out.energy_start)) return out;  // the start must be flip-free

  SparseCholesky cholesky("refinement");
  const Eigen::SparseMatrix<double> CtC = rows.C.transpose() * rows.C;
  auto stack = [&](const MatX2d& uv, const Eigen::VectorXd& a) {
    Eigen::VectorXd x(size);
    x << uv.col(0), uv.col(1), a;
    return x;
  };
  double energy = out.energy_start;
  for (int it = 0; it < max_iterations; ++it) {
    // SLIM proxy: sum_t A_t |W_t (J_t - R_t)|^2, W from the singular values
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(36 * faces.size() + size);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
    for (const FaceData& d : faces) {
      const Eigen::Matrix2d J = jacobian(d, out.uv);
      Eigen::JacobiSVD<Eigen::Matrix2d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix2d U = svd.matrixU(), V = svd.matrixV();
      Eigen::Vector2d s = svd.singularValues();
      if (U.determinant() * V.determinant() < 0) {  // keep R a rotation
        U.col(1) *= -1;
        s(1) *= -1;
      }
      const Eigen::Matrix2d R = U * V.transpose();
      Eigen::Vector2d w2;
      for (int i = 0; i < 2; ++i) {
        const double si = std::abs(s(i));
        w2(i) = std::abs(si - 1) < 1e-8 ? 4.0 : (si - std::pow(si, -3)) / (si - 1);
      }
      const Eigen::Matrix2d M = U * w2.asDiagonal() * U.transpose();
      const Eigen::Matrix3d GtG = d.G.transpose() * d.G;
      const Eigen::Matrix<double, 2, 3> MRG = M * R * d.G;
      for (int p = 0; p < 2; ++p) {
        for (int i = 0; i < 3; ++i) {
          b(p * n + d.v[i]) += d.area * MRG(p, i);
          for (int q = 0; q < 2; ++q)
            for (int j = 0; j < 3; ++j) {
              const int r = p * n + d.v[i], c = q * n + d.v[j];
              if (r >= c) triplets.emplace_back(r, c, d.area * M(p, q) * GtG(i, j));
            }
        }
      }
    }
    Eigen::SparseMatrix<double> H(size, size);
    H.setFromTriplets(triplets.begin(), triplets.end());
    // a little proximal weight fixes the free rotation and translation, and
    // a weak pull of the scales towards 1 keeps them determined
    const double proximal = 1e-9 * H.diagonal().maxCoeff();
    const Eigen::VectorXd x0 = stack(out.uv, alpha);
    Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(size, proximal);
    b.head(2 * n) += proximal * x0.head(2 * n);
    b.tail(rows.scales).array() += proximal;
    H += Eigen::SparseMatrix<double>(diagonal.asDiagonal());
    const double rho = 1e4 * H.diagonal().maxCoeff();
    cholesky.factorize(H + rho * CtC);
    // augmented Lagrangian: the proxy minimiser with C x = d to round-off
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows.C.rows()), x = x0;
    for (int k = 0; k < 50; ++k) {
      x = cholesky.solve(b + rows.C.transpose() * (rho * rows.d - lambda));
      const Eigen::VectorXd r = rows.C * x - rows.d;
      if (r.size() == 0 || r.cwiseAbs().maxCoeff() < 1e-14) break;
      lambda += rho * r;
    }
    MatX2d dir(n, 2);
    dir.col(0) = x.segment(0, n) - x0.segment(0, n);
    dir.col(1) = x.segment(n, n) - x0.segment(n, n);
    const Eigen::VectorXd dalpha = x.tail(rows.scales) - alpha;
    double t = std::min(1.0, 0.9 * max_flip_free_step(faces, out.uv, dir));
    for (int a = 0; a < rows.scales; ++a)  // no scale may reach zero (a line turned back)
      if (dalpha(a) < 0) t = std::min(t, -0.9 * alpha(a) / dalpha(a));
    // backtrack on the energy (with the constraints still short of holding,
    // any flip-free step toward them is progress)
    const bool feasible = rows.C.rows() == 0 || (rows.C * x0 - rows.d).cwiseAbs().maxCoeff() < 1e-12;
    MatX2d trial;
    double trial_energy = kInf;
    for (int k = 0; k < 30; ++k, t *= 0.5) {
      trial = out.uv + t * dir;
      trial_energy = total_energy(faces, trial);
      if (std::isfinite(trial_energy) && (!feasible || trial_energy <= energy)) break;
    }
    if (!std::isfinite(trial_energy)) break;
    out.uv = trial;
    alpha += t * dalpha;
    out.iterations = it + 1;
    const double previous = energy;
    energy = trial_energy;
    if (feasible && previous - energy < 1e-6 * previous) break;
  }
  out.energy_end = energy;
  out.violation = rows.C.rows() ? (rows.C * stack(out.uv, alpha) - rows.d).cwiseAbs().maxCoeff() : 0.0;
  out.success = std::isfinite(energy) && out.violation < 1e-10 && flipped_faces(mesh, out.uv).empty() &&
                (alpha.array() > 0).all();
  return out;
}

}  // namespace cuv

namespace cuv {

StageReport refine_stage(const TriMesh& mesh, const LocalFrames& frames, const Topology& topology,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         const Options& options, MatX2d& uv, std::vector<int>& flipped) {
  StageReport report;
  report.energy_before = symmetric_dirichlet(mesh, frames, uv);
  const bool wanted = flipped.empty() ? options.minimize_distortion : options.refine;
  if (!wanted || options.refine_iterations <= 0) return report;
  MatX2d start = uv;
  if (!flipped.empty()) {
    start = tutte_embedding(mesh, topology);
    double area2 = 0, area3 = 0;  // at the mesh's own scale, where the energy is lowest
    for (auto f : mesh.faces()) {
      area2 += signed_uv_area(mesh, start, f);
      area3 += frames.area[f.idx()];
    }
    start *= std::sqrt(area3 / area2);
  }
  const EdgeRows rows = build_edge_rows(mesh, frames, theta, constraints, true);
  const RefineResult r = refine_flip_free(mesh, frames, rows, start, options.refine_iterations);
  report.refine_iterations = r.iterations;
  if (r.success && (!flipped.empty() || r.energy_end < report.energy_before)) {
    uv = r.uv;
    flipped.clear();
    report.stage = "refinement";
    report.energy_after = r.energy_end;
  } else {
    report.energy_after = report.energy_before;
  }
  return report;
}

}  // namespace cuv
