#include "cuv/constraint_residuals.h"

#include <cmath>
#include <complex>
#include <map>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "cuv/chains.h"
#include "cuv/shape_outline.h"

namespace cuv {
namespace {

using Points = std::vector<Eigen::Vector2d>;

double line_residual(const Points& P) {
  Eigen::MatrixXd X(P.size(), 2);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : P) c += p / double(P.size());
  double length = 0;
  for (size_t k = 0; k < P.size(); ++k) {
    X.row(k) = (P[k] - c).transpose();
    if (k) length += (P[k] - P[k - 1]).norm();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinV);
  return (X * svd.matrixV().col(1)).cwiseAbs().maxCoeff() / length;
}

double axis_residual(const Points& P, char axis, int sense) {
  const Eigen::Vector2d d = P.back() - P.front();
  const double angle = std::atan2(d.y(), d.x());
  return std::abs(std::remainder(angle - axis_angle(axis, sense), axis_period(sense)));
}

double circle_residual(const Points& P) {
  Eigen::MatrixXd A(P.size(), 3);
  Eigen::VectorXd b(P.size());
  for (size_t k = 0; k < P.size(); ++k) {
    A.row(k) << 2 * P[k].x(), 2 * P[k].y(), 1;
    b(k) = P[k].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  double mean = 0, worst = 0;
  for (const auto& p : P) mean += (p - s.head<2>()).norm() / double(P.size());
  for (const auto& p : P) worst = std::max(worst, std::abs((p - s.head<2>()).norm() - mean));
  return worst / mean;
}

// Best similarity (no reflection) from X to P; largest distance / P's diameter.
double similarity_residual(const Points& X, const Points& P) {
  std::complex<double> cx, cp;
  for (size_t k = 0; k < X.size(); ++k) {
    cx += std::complex<double>(X[k].x(), X[k].y()) / double(X.size());
    cp += std::complex<double>(P[k].x(), P[k].y()) / double(P.size());
  }
  std::complex<double> num, den;
  for (size_t k = 0; k < X.size(); ++k) {
    const auto a = std::complex<double>(X[k].x(), X[k].y()) - cx;
    const auto b = std::complex<double>(P[k].x(), P[k].y()) - cp;
    num += std::conj(a) * b;
    den += std::conj(a) * a;
  }
  const auto z = num / den;
  double worst = 0, diameter = 0;
  for (size_t k = 0; k < X.size(); ++k) {
    const auto a = std::complex<double>(X[k].x(), X[k].y()) - cx;
    const auto b = std::complex<double>(P[k].x(), P[k].y()) - cp;
    worst = std::max(worst, std::abs(b - z * a));
    for (size_t j = 0; j < k; ++j) diameter = std::max(diameter, (P[k] - P[j]).norm());
  }
  return worst / diameter;
}

Points side_points(const Island& island, const MatX2d& uv, const ChainSide& side, bool closed) {
  const TriMesh& mesh = island.mesh;
  Points P;
  for (auto h : side.halfedges) P.push_back(uv.row(mesh.from_vertex_handle(h).idx()).transpose());
  if (!closed) P.push_back(uv.row(mesh.to_vertex_handle(side.halfedges.back()).idx()).transpose());
  return P;
}

double region_residual(const MeshInput& in, const std::vector<Island>& islands,
                       const std::vector<MatX2d>& uv, const std::vector<int>& faces) {
  std::map<int, std::pair<int, int>> where;
  for (const Island& island : islands)
    for (size_t k = 0; k < island.triangles.size(); ++k) where[island.triangles[k]] = {island.index, int(k)};
  std::vector<double> ratio;
  for (int f : faces) {
    const auto [i, k] = where.at(f);
    for (int c = 0; c < 3; ++c) {
      const int a = islands[i].corner_vertex[k][c], b = islands[i].corner_vertex[k][(c + 1) % 3];
      const double l3 = (in.vertices.row(in.triangles(f, c)) - in.vertices.row(in.triangles(f, (c + 1) % 3))).norm();
      ratio.push_back((uv[i].row(a) - uv[i].row(b)).norm() / l3);
    }
  }
  double mean = 0, worst = 0;
  for (double r : ratio) mean += r / double(ratio.size());
  for (double r : ratio) worst = std::max(worst, std::abs(r / mean - 1));
  return worst;
}

}  // namespace

std::vector<ConstraintReport> measure_constraints(const MeshInput& in,
                                                  const std::vector<Island>& islands,
                                                  const std::vector<MatX2d>& uv) {
  std::vector<ConstraintReport> out;
  if (in.constraints.empty()) return out;
  const EdgeIndex index = index_constraint_edges(islands, in.constraints, static_cast<int>(in.vertices.rows()));
  for (size_t ci = 0; ci < in.constraints.size(); ++ci) {
    const Constraint& c = in.constraints[ci];
    double r = 0;
    auto sides = [&] { return find_chain_sides(islands, index, c.vertices, c.closed, "constraint"); };
    switch (c.type) {
      case ConstraintType::Line:
        for (const ChainSide& s : sides()) {
          const Points P = side_points(islands[s.island], uv[s.island], s, false);
          r = std::max(r, line_residual(P));
          if (c.axis) r = std::max(r, axis_residual(P, c.axis, c.sense));
        }
        break;
      case ConstraintType::Circle:
        for (const ChainSide& s : sides())
          r = std::max(r, circle_residual(side_points(islands[s.island], uv[s.island], s, true)));
        break;
      case ConstraintType::Shape:
        for (const ChainSide& s : sides()) {
          const Points P = side_points(islands[s.island], uv[s.island], s, c.closed);
          Points X = shape_outline(islands[s.island].mesh, s, c.closed);
          double fit = similarity_residual(X, P);
          if (c.closed) {  // (the lowering may have mirrored it to turn the right way: lower_constraints.cpp)
            for (Eigen::Vector2d& x : X) x.y() = -x.y();
            fit = std::min(fit, similarity_residual(X, P));
          }
          r = std::max(r, fit);
        }
        break;
      case ConstraintType::Region:
        r = region_residual(in, islands, uv, c.faces);
        break;
      case ConstraintType::Angle: {
        Eigen::Vector2d e[2];
        for (int k = 0; k < 2; ++k) {
          const auto [i, h] = find_directed_edge(islands, index, c.edges[k][0], c.edges[k][1]).front();
          const TriMesh& mesh = islands[i].mesh;
          e[k] = (uv[i].row(mesh.to_vertex_handle(h).idx()) - uv[i].row(mesh.from_vertex_handle(h).idx())).transpose();
        }
        const double angle = std::atan2(e[0].x() * e[1].y() - e[0].y() * e[1].x(), e[0].dot(e[1]));
        r = std::abs(std::remainder(angle - c.degrees * M_PI / 180, 2 * M_PI));
        break;
      }
      case ConstraintType::Pin:
        for (const Island& island : islands)
          for (size_t v = 0; v < island.source_vertex.size(); ++v)
            if (island.source_vertex[v] == c.vertex)
              r = std::max(r, (uv[island.index].row(v).transpose() - c.uv).norm());
        break;
    }
    if (!std::isfinite(r)) r = 1e300;
    out.push_back({type_name(c.type), r, r < 1e-6});
  }
  return out;
}

}  // namespace cuv
