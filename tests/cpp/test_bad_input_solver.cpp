// Degenerate geometry inside the solver: cotangent weights of slivers stay
// bounded and positive semi-definite, the frames of a degenerate triangle
// stay finite, needles do not poison the factorisation, and every
// factorisation refuses non-finite input and reports CHOLMOD's / SPQR's
// failure as a SolverError instead of returning garbage.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "cuv/errors.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/sparse_qr.h"
#include "cuv/local_frames.h"
#include "cuv/unwrap.h"
#include "geometry_checks.h"
#include "mesh_fixtures.h"

namespace cuv_test {
namespace {

cuv::TriMesh triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  cuv::TriMesh mesh;
  const auto va = mesh.add_vertex({a.x(), a.y(), a.z()}), vb = mesh.add_vertex({b.x(), b.y(), b.z()}),
             vc = mesh.add_vertex({c.x(), c.y(), c.z()});
  mesh.add_face(va, vb, vc);
  return mesh;
}

// The per-face energy 1/2 sum_k c_k |u_{k+1} - u_k - t_k|^2 is PSD iff
// c0 c1 + c1 c2 + c2 c0 >= 0 and c0 + c1 + c2 >= 0.
void expect_psd_and_bounded(const std::array<double, 3>& c, const std::string& what) {
  const double scale = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2]), 1.0});
  EXPECT_GE(c[0] * c[1] + c[1] * c[2] + c[2] * c[0], -1e-9 * scale * scale) << what;
  EXPECT_GT(c[0] + c[1] + c[2], 0) << what;
  for (double x : c) {
    EXPECT_TRUE(std::isfinite(x)) << what;
    EXPECT_LE(std::abs(x), 1001.0) << what;
  }
}

TEST(SolverDegenerate, SliverCotangentsAreBoundedAndPositiveSemiDefinite) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double height : {1.0, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12, 1e-15}) {
    for (int trial = 0; trial < 50; ++trial) {
      // needles (apex near the base) and caps (apex near the middle): every angle pattern
      const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(u(rng) * 1.5, height * (1 + u(rng)) / 2 + 1e-300, 0);
      const cuv::LocalFrames f = cuv::compute_local_frames(triangle(a, b, c));
      expect_psd_and_bounded(f.cot[0], "height " + std::to_string(height));
      double sum = 0;
      for (double x : f.angle[0]) sum += x;
      EXPECT_NEAR(sum, M_PI, 1e-12);  // step 1 sees the true angles
    }
  }
}

TEST(SolverDegenerate, OrdinaryTrianglesKeepTheirExactCotangents) {
  const cuv::LocalFrames f =
      cuv::compute_local_frames(triangle({0, 0, 0}, {2, 0, 0.5}, {0.3, 1.7, -0.2}));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.cot[0][k], 1 / std::tan(f.angle[0][(k + 2) % 3]), 1e-13);
  // cot A cot B + cot B cot C + cot C cot A = 1 for any triangle
  const auto& c = f.cot[0];
  EXPECT_NEAR(c[0] * c[1] + c[1] * c[2] + c[2] * c[0], 1.0, 1e-12);
}

TEST(SolverDegenerate, FramesOfACollinearTriangleStayFinite) {
  // validation rejects it before the solver, but the frames must not make NaN of it
  const cuv::LocalFrames f = cuv::compute_local_frames(triangle({0, 0, 0}, {1, 1, 1}, {3, 3, 3}));
  for (const auto& p : f.corner[0]) EXPECT_TRUE(p.allFinite());
  for (double x : f.cot[0]) EXPECT_TRUE(std::isfinite(x));
  EXPECT_EQ(f.area[0], 0.0);
  expect_psd_and_bounded(f.cot[0], "collinear");
}

// A planar grid with one needle of relative height h on its border edge.
cuv::MeshInput planar_needle(double h) {
  cuv::MeshInput in = grid(4);
  in.vertices.conservativeResize(26, 3);
  in.vertices.row(25) << 0.625, 0.25 * h, 0;
  std::vector<std::array<int, 3>> t;
  for (int f = 0; f < in.triangles.rows(); ++f)
    if (!(in.triangles(f, 0) == 2 && in.triangles(f, 1) == 3 && in.triangles(f, 2) == 8))
      t.push_back({in.triangles(f, 0), in.triangles(f, 1), in.triangles(f, 2)});
  t.push_back({2, 3, 25});
  t.push_back({25, 3, 8});
  t.push_back({2, 25, 8});
  in.triangles.resize(static_cast<Eigen::Index>(t.size()), 3);
  for (size_t f = 0; f < t.size(); ++f) in.triangles.row(static_cast<Eigen::Index>(f)) << t[f][0], t[f][1], t[f][2];
  return in;
}

TEST(SolverDegenerate, NeedlesDoNotPoisonThePlanarSolution) {
  // with the plain cotangents the edge error grew like 1/h: 5e-7 at 1e-9,
  // 2.5e-4 at 1e-12, 3e-3 at 1e-13 (measured); bounded weights keep it at round-off
  for (double h : {1e-3, 1e-6, 1e-9, 1e-12, 1e-13}) {
    const cuv::MeshInput in = planar_needle(h);
    const cuv::Result r = cuv::unwrap(in);
    EXPECT_TRUE(r.uv.allFinite());
    EXPECT_EQ(count_flipped(r), 0) << "h " << h;
    EXPECT_LT(max_edge_length_error(in, r), 1e-9) << "h " << h;
  }
}

TEST(SolverDegenerate, CholeskyRefusesNonFiniteInputAndReportsNotPositiveDefinite) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = std::numeric_limits<double>::quiet_NaN();
  A.makeCompressed();
  cuv::SparseCholesky nan_case("test matrix");
  try {
    nan_case.factorize(A);
    FAIL() << "no error";
  } catch (const cuv::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("test matrix"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
  Eigen::SparseMatrix<double> B(2, 2);  // lower triangle of [[1, 2], [2, 1]]: indefinite
  B.insert(0, 0) = 1;
  B.insert(1, 0) = 2;
  B.insert(1, 1) = 1;
  B.makeCompressed();
  cuv::SparseCholesky indefinite("indefinite matrix");
  try {
    indefinite.factorize(B);
    FAIL() << "no error";
  } catch (const cuv::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
  Eigen::SparseMatrix<double> I(2, 2);
  I.insert(0, 0) = 1;
  I.insert(1, 1) = 1;
  I.makeCompressed();
  cuv::SparseCholesky ok("identity");
  ok.factorize(I);
  EXPECT_THROW(ok.solve(Eigen::MatrixXd::Constant(2, 1, std::numeric_limits<double>::infinity())), cuv::SolverError);
}

TEST(SolverDegenerate, QrRefusesNonFiniteInput) {
  Eigen::SparseMatrix<double> A(1, 2);
  A.insert(0, 0) = 1;
  A.insert(0, 1) = 1;
  A.makeCompressed();
  Eigen::VectorXd b(1);
  b << std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cuv::min_norm_solve(A, b, "test rows"), cuv::SolverError);
  b << 2;
  const Eigen::VectorXd x = cuv::min_norm_solve(A, b, "test rows");
  EXPECT_NEAR(x(0), 1, 1e-12);
  EXPECT_NEAR(x(1), 1, 1e-12);
  A.coeffRef(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cuv::min_norm_solve(A, b, "test rows"), cuv::SolverError);
}

TEST(SolverDegenerate, ExtremeButValidScalesNeverGiveNaN) {
  for (double scale : {1e-90, 1e-30, 1e-12, 1e12, 1e30, 1e90}) {
    cuv::MeshInput in = grid(6, [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); });
    in.vertices *= scale;
    in.vertices.col(0).array() += 7 * scale;
    const cuv::Result r = cuv::unwrap(in);
    EXPECT_TRUE(r.uv.allFinite()) << scale;
    EXPECT_EQ(count_flipped(r), 0) << scale;
    EXPECT_LT(max_corner_gap(in, r, false), 1e-9 * scale) << scale;
    EXPECT_TRUE(std::isfinite(r.distortion.conformal) && std::isfinite(r.distortion.isometric)) << scale;
  }
}

}  // namespace
}  // namespace cuv_test
