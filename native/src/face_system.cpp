#include "cuv/face_system.h"

#include <algorithm>

#include <Eigen/LU>

namespace cuv {

std::vector<FaceGeometry> face_geometry(const TriMesh& mesh, const LocalFrames& frames) {
  std::vector<FaceGeometry> out(mesh.n_faces());
  for (auto f : mesh.faces()) {
    FaceGeometry& d = out[f.idx()];
    for (int k = 0; k < 3; ++k) d.v[k] = mesh.from_vertex_handle(face_halfedge(mesh, f, k)).idx();
    const auto& c = frames.corner[f.idx()];
    Eigen::Matrix2d P;
    P << c[1] - c[0], c[2] - c[0];
    Eigen::Matrix<double, 2, 3> D;
    D << -1, 1, 0, -1, 0, 1;
    d.G = P.transpose().inverse() * D;
    d.area = frames.area[f.idx()];
  }
  return out;
}

Eigen::Matrix2d face_jacobian(const FaceGeometry& d, const MatX2d& uv) {
  Eigen::Matrix<double, 3, 2> X;
  for (int k = 0; k < 3; ++k) X.row(k) = uv.row(d.v[k]);
  return (d.G * X).transpose();
}

int inverted_faces(const std::vector<FaceGeometry>& faces, const MatX2d& uv) {
  int count = 0;
  for (const FaceGeometry& d : faces) {
    const Eigen::Vector2d e1 = uv.row(d.v[1]) - uv.row(d.v[0]), e2 = uv.row(d.v[2]) - uv.row(d.v[0]);
    if (!(e1.x() * e2.y() - e1.y() * e2.x() > 0)) ++count;
  }
  return count;
}

namespace {

// position of (r, c), r >= c, in the compressed column-major lower triangle
int find_entry(const Eigen::SparseMatrix<double>& M, int r, int c) {
  const int* inner = M.innerIndexPtr();
  const int begin = M.outerIndexPtr()[c], end = M.outerIndexPtr()[c + 1];
  const int* p = std::lower_bound(inner + begin, inner + end, r);
  return static_cast<int>(p - inner);
}

}  // namespace

std::array<int, 6> face_dofs(const FaceGeometry& d, int n) {
  return {d.v[0], d.v[1], d.v[2], n + d.v[0], n + d.v[1], n + d.v[2]};
}

FaceSystem::FaceSystem(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows) {
  const int size = 2 * n + rows.scales;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(21 * faces.size() + size);
  for (const FaceGeometry& d : faces) {
    const auto dof = face_dofs(d, n);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b <= a; ++b) t.emplace_back(std::max(dof[a], dof[b]), std::min(dof[a], dof[b]), 0.0);
  }
  for (int i = 0; i < size; ++i) t.emplace_back(i, i, 0.0);
  Eigen::SparseMatrix<double> CtC = rows.C.transpose() * rows.C;
  CtC.makeCompressed();
  for (int c = 0; c < CtC.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(CtC, c); it; ++it)
      if (it.row() >= c) t.emplace_back(it.row(), c, 0.0);
  M_.resize(size, size);
  M_.setFromTriplets(t.begin(), t.end());
  M_.makeCompressed();
  face_index_.resize(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto dof = face_dofs(faces[f], n);
    int k = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b <= a; ++b)
        face_index_[f][k++] = find_entry(M_, std::max(dof[a], dof[b]), std::min(dof[a], dof[b]));
  }
  diagonal_index_.resize(size);
  for (int i = 0; i < size; ++i) diagonal_index_[i] = find_entry(M_, i, i);
  for (int c = 0; c < CtC.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(CtC, c); it; ++it)
      if (it.row() >= c) {
        ctc_index_.push_back(find_entry(M_, static_cast<int>(it.row()), c));
        ctc_value_.push_back(it.value());
      }
}

void FaceSystem::zero() { std::fill(M_.valuePtr(), M_.valuePtr() + M_.nonZeros(), 0.0); }

void FaceSystem::add_face(int f, const Eigen::Matrix<double, 6, 6>& H) {
  double* v = M_.valuePtr();
  const auto& index = face_index_[f];
  int k = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b <= a; ++b) v[index[k++]] += H(a, b);
}

void FaceSystem::add_diagonal(double value) {
  double* v = M_.valuePtr();
  for (int i : diagonal_index_) v[i] += value;
}

void FaceSystem::add_diagonal(int i, double value) { M_.valuePtr()[diagonal_index_[i]] += value; }

void FaceSystem::add_CtC(double rho) {
  double* v = M_.valuePtr();
  for (size_t k = 0; k < ctc_index_.size(); ++k) v[ctc_index_[k]] += rho * ctc_value_[k];
}

double FaceSystem::max_diagonal() const {
  double m = 0;
  for (int i : diagonal_index_) m = std::max(m, M_.valuePtr()[i]);
  return m;
}

}  // namespace cuv
