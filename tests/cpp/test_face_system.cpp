// The untangling's and the refinement's matrix (face_system.h) filled in
// place equals the same terms summed by a plain triplet assembly: every
// face block, diagonal and C^T C entry lands where it belongs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "cuv/face_system.h"

namespace cuv_test {
namespace {

// A strip of quads split into triangles over (cols + 1) x 2 vertices.
std::vector<cuv::FaceGeometry> strip(int cols) {
  std::vector<cuv::FaceGeometry> faces;
  for (int c = 0; c < cols; ++c) {
    const int a = c, b = c + 1, d = cols + 1 + c, e = cols + 2 + c;
    cuv::FaceGeometry f1, f2;
    f1.v = {a, b, e};
    f2.v = {a, e, d};
    f1.G.setZero();
    f2.G.setZero();
    f1.area = f2.area = 1;
    faces.push_back(f1);
    faces.push_back(f2);
  }
  return faces;
}

Eigen::Matrix<double, 6, 6> face_block(int f) {
  Eigen::Matrix<double, 6, 6> H;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) H(i, j) = std::cos(1.0 + f + 0.7 * (i + j)) + (i == j ? 3.0 : 0.0);
  return (H + H.transpose()) / 2;
}

TEST(FaceSystem, InPlaceFillEqualsATripletAssembly) {
  const int cols = 7, n = 2 * (cols + 1);
  const std::vector<cuv::FaceGeometry> faces = strip(cols);
  cuv::EdgeRows rows;
  rows.scales = 2;
  const int size = 2 * n + rows.scales;
  // a pin (one entry), a line row over u and v of two vertices, a row with a scale
  std::vector<Eigen::Triplet<double>> c = {{0, 3, 1.0},       {1, 2, 0.5},          {1, n + 9, -2.0},
                                           {1, 12, 1.5},      {2, 5, 1.0},          {2, n + 5, 1.0},
                                           {2, 2 * n, -0.25}, {2, 2 * n + 1, 0.75}};
  rows.C.resize(3, size);
  rows.C.setFromTriplets(c.begin(), c.end());

  cuv::FaceSystem system(faces, n, rows);
  system.zero();
  const double rho = 10, shift = 0.5;
  for (size_t f = 0; f < faces.size(); ++f) system.add_face(static_cast<int>(f), face_block(static_cast<int>(f)));
  system.add_diagonal(shift);
  system.add_diagonal(2 * n + 1, 4.0);
  system.add_CtC(rho);

  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(size, size);
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto dof = cuv::face_dofs(faces[f], n);
    const Eigen::Matrix<double, 6, 6> H = face_block(static_cast<int>(f));
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) expected(dof[a], dof[b]) += H(a, b);
  }
  expected.diagonal().array() += shift;
  expected(2 * n + 1, 2 * n + 1) += 4.0;
  const Eigen::MatrixXd Cd = Eigen::MatrixXd(rows.C);
  expected += rho * Cd.transpose() * Cd;

  const Eigen::SparseMatrix<double>& M = system.matrix();
  ASSERT_EQ(M.rows(), size);
  const Eigen::MatrixXd lower = Eigen::MatrixXd(M);
  EXPECT_EQ(lower.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0);
  const Eigen::MatrixXd full = Eigen::MatrixXd(Eigen::SparseMatrix<double>(M.selfadjointView<Eigen::Lower>()));
  EXPECT_LT((full - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(system.max_diagonal(), expected.diagonal().maxCoeff());
  // each column's rows sorted and stored once, as CHOLMOD takes them
  for (int col = 0; col < M.outerSize(); ++col)
    for (int k = M.outerIndexPtr()[col] + 1; k < M.outerIndexPtr()[col + 1]; ++k)
      EXPECT_LT(M.innerIndexPtr()[k - 1], M.innerIndexPtr()[k]) << col;
}

}  // namespace
}  // namespace cuv_test
