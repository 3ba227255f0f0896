// The untangling energy's gradient and projected Hessian against finite
// differences and a numerical eigen-decomposition.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

#include "cuv/untangle_energy.h"

namespace cuv_test {
namespace {

Eigen::Matrix2d as_matrix(const Eigen::Vector4d& j) {
  Eigen::Matrix2d J;
  J << j(0), j(1), j(2), j(3);
  return J;
}

// Jacobians of every kind: rotations, shears, inverted, nearly singular,
// conformal (no anti-conformal part) and anti-conformal (a reflection).
std::vector<Eigen::Vector4d> jacobians() {
  std::vector<Eigen::Vector4d> out{{1, 0, 0, 1},   {0.6, -0.8, 0.8, 0.6}, {2, 0.5, 0, 0.3}, {1, 0, 0, -1},
                                   {0.3, 2, 1, -0.4}, {1e-3, 0, 0, 2},   {-1, 0.2, 0.1, 0.7}};
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 40; ++i) out.emplace_back(normal(random), normal(random), normal(random), normal(random));
  return out;
}

TEST(UntangleEnergy, GradientAndHessianMatchFiniteDifferences) {
  for (double eps : {1e-1, 1e-2, 0.5}) {
    for (const Eigen::Vector4d& j : jacobians()) {
      Eigen::Vector4d g;
      Eigen::Matrix4d projected;
      cuv::untangle_energy(as_matrix(j), eps, &g, &projected);
      // central differences: the gradient of the energy, the Hessian of the gradient
      const double h = 1e-6 * (1 + j.norm());
      Eigen::Matrix4d H;
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector4d up = j, down = j;
        up(k) += h;
        down(k) -= h;
        const double e_up = cuv::untangle_energy(as_matrix(up), eps, nullptr, nullptr);
        const double e_down = cuv::untangle_energy(as_matrix(down), eps, nullptr, nullptr);
        EXPECT_NEAR(g(k), (e_up - e_down) / (2 * h), 1e-5 * (1 + g.norm())) << j.transpose() << " eps " << eps;
        Eigen::Vector4d g_up, g_down;
        Eigen::Matrix4d unused;
        cuv::untangle_energy(as_matrix(up), eps, &g_up, &unused);
        cuv::untangle_energy(as_matrix(down), eps, &g_down, &unused);
        H.col(k) = (g_up - g_down) / (2 * h);
      }
      H = 0.5 * (H + H.transpose()).eval();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(H);
      const Eigen::Matrix4d expected = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
                                       es.eigenvectors().transpose();
      EXPECT_LT((projected - expected).norm(), 1e-5 * (1 + expected.norm())) << j.transpose() << " eps " << eps;
      EXPECT_LT((projected - projected.transpose()).norm(), 1e-12 * (1 + projected.norm()));
    }
  }
}

}  // namespace
}  // namespace cuv_test
