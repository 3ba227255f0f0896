#pragma once
// The per-face untangling energy of Garanzha et al. 2021 (untangle.h),
//   f(J) = ((1 - th) |J|_F^2 + th (1 + det^2)) / chi(det, eps),
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,  th = kUntangleTheta,
// with its gradient and its Hessian projected onto the positive
// semi-definite matrices, all in J's entries (a, b, c, d), J = [a b; c d].

#include <Eigen/Core>

namespace cuv {

// The area term's share. The paper's 1/128 is for a fixed boundary; with a
// free one the map shrinks while eps is large (measured: mushroom took 56
// Newton steps and lion-head 29 at 1/128, 7 and 18 at 1/2).
constexpr double kUntangleTheta = 0.5;

double untangle_chi(double D, double eps);

// The energy; with grad and hess (both or neither) also its gradient and
// PSD-projected Hessian. The projection is in closed form: f depends on J
// only through |J|_F^2 = P + R and det J = (P - R) / 2, where P and R are
// the squared lengths of J's conformal and anti-conformal parts (two
// orthogonal planes of R^4), so the Hessian's eigenvectors are the
// tangents of the two circles and a 2 x 2 block of the two radii.
double untangle_energy(const Eigen::Matrix2d& J, double eps, Eigen::Vector4d* grad, Eigen::Matrix4d* hess);

}  // namespace cuv
