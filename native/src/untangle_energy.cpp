#include "cuv/untangle_energy.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace cuv {

namespace {

// chi with s = sqrt(eps^2 + D^2) given; no cancellation for D << 0
double chi(double D, double eps, double s) { return D >= 0 ? 0.5 * (D + s) : 0.5 * eps * eps / (s - D); }

}  // namespace

double untangle_chi(double D, double eps) { return chi(D, eps, std::sqrt(eps * eps + D * D)); }

double untangle_energy(const Eigen::Matrix2d& J, double eps, Eigen::Vector4d* grad, Eigen::Matrix4d* hess) {
  constexpr double th = kUntangleTheta;
  const double a = J(0, 0), b = J(0, 1), c = J(1, 0), d = J(1, 1);
  const double D = a * d - b * c;
  const double s = std::sqrt(eps * eps + D * D);
  const double x = chi(D, eps, s);
  const double I2 = a * a + b * b + c * c + d * d;
  const double F = (1 - th) * I2 + th * (1 + D * D);
  const double E = F / x;
  if (!grad) return E;
  // derivatives of E(I2, D): chi' = chi / s, chi'' = eps^2 / (2 s^3)
  const double x1 = x / s, x2 = 0.5 * eps * eps / (s * s * s);
  const double E_I = (1 - th) / x;
  const double E_D = 2 * th * D / x - F * x1 / (x * x);
  const double E_ID = -(1 - th) * x1 / (x * x);
  const double E_DD = 2 * th / x - 4 * th * D * x1 / (x * x) - F * x2 / (x * x) + 2 * F * x1 * x1 / (x * x * x);
  const Eigen::Vector4d gD(d, -c, -b, a);  // d det / d(a, b, c, d)
  *grad = 2 * E_I * Eigen::Vector4d(a, b, c, d) + E_D * gD;

  // J = conformal part + anti-conformal part, coordinates z1 = (p, q),
  // z2 = (r, s) in an orthonormal basis of R^4; P = |z1|^2, R = |z2|^2.
  const double k = std::sqrt(0.5);
  const Eigen::Vector2d z1(k * (a + d), k * (c - b)), z2(k * (a - d), k * (b + c));
  const double P = z1.squaredNorm(), R = z2.squaredNorm();
  // E as a function of P and R (I2 = P + R, D = (P - R) / 2)
  const double f_P = E_I + 0.5 * E_D, f_R = E_I - 0.5 * E_D;
  const double f_PP = E_ID + 0.25 * E_DD, f_RR = -E_ID + 0.25 * E_DD, f_PR = -0.25 * E_DD;
  // unit radial and tangential directions of each plane (any, at the origin)
  const Eigen::Vector2d u1 = P > 0 ? Eigen::Vector2d(z1 / std::sqrt(P)) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d u2 = R > 0 ? Eigen::Vector2d(z2 / std::sqrt(R)) : Eigen::Vector2d(1, 0);
  // back to (a, b, c, d): z1 direction (p, q) -> k (p, -q, q, p); z2 direction (r, s) -> k (r, s, s, -r)
  auto from_z1 = [&](const Eigen::Vector2d& v) { return Eigen::Vector4d(k * v.x(), -k * v.y(), k * v.y(), k * v.x()); };
  auto from_z2 = [&](const Eigen::Vector2d& v) { return Eigen::Vector4d(k * v.x(), k * v.y(), k * v.y(), -k * v.x()); };
  const Eigen::Vector4d radial1 = from_z1(u1), tangent1 = from_z1(Eigen::Vector2d(-u1.y(), u1.x()));
  const Eigen::Vector4d radial2 = from_z2(u2), tangent2 = from_z2(Eigen::Vector2d(-u2.y(), u2.x()));
  // the radii's 2 x 2 block (the Hessian of E(|z1|^2, |z2|^2) along u1, u2)
  Eigen::Matrix2d B;
  B << 2 * f_P + 4 * f_PP * P, 4 * f_PR * std::sqrt(P * R), 4 * f_PR * std::sqrt(P * R), 2 * f_R + 4 * f_RR * R;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> radii;
  radii.computeDirect(B);
  hess->noalias() = std::max(2 * f_P, 0.0) * tangent1 * tangent1.transpose() +
                    std::max(2 * f_R, 0.0) * tangent2 * tangent2.transpose();
  for (int i = 0; i < 2; ++i) {
    const double lambda = radii.eigenvalues()(i);
    if (!(lambda > 0)) continue;
    const Eigen::Vector4d v = radii.eigenvectors()(0, i) * radial1 + radii.eigenvectors()(1, i) * radial2;
    hess->noalias() += lambda * v * v.transpose();
  }
  return E;
}

}  // namespace cuv
