#include "mesh_fixtures.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <vector>

namespace cuv_test {
namespace {

cuv::MatX3i to_triangles(const std::vector<std::array<int, 3>>& T) {
  cuv::MatX3i F(T.size(), 3);
  for (size_t i = 0; i < T.size(); ++i) F.row(i) << T[i][0], T[i][1], T[i][2];
  return F;
}

// Quads of a rings x sectors lattice, counter-clockwise seen from +normal
// of (u, v) = (sector, ring) order; `wrap` closes the sectors.
std::vector<std::array<int, 3>> lattice(int rings, int sectors, bool wrap) {
  std::vector<std::array<int, 3>> T;
  const int width = wrap ? sectors : sectors + 1;
  const int cols = wrap ? sectors : sectors;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < cols; ++s) {
      const int a = r * width + s, b = r * width + (s + 1) % width;
      const int c = (r + 1) * width + (s + 1) % width, d = (r + 1) * width + s;
      T.push_back({a, b, c});
      T.push_back({a, c, d});
    }
  return T;
}

}  // namespace

cuv::MeshInput grid(int n, const std::function<double(double, double)>& height) {
  cuv::MeshInput in;
  in.vertices.resize((n + 1) * (n + 1), 3);
  for (int r = 0; r <= n; ++r)
    for (int s = 0; s <= n; ++s) {
      const double x = s / double(n), y = r / double(n);
      in.vertices.row(r * (n + 1) + s) << x, y, height ? height(x, y) : 0.0;
    }
  in.triangles = to_triangles(lattice(n, n, false));
  return in;
}

int grid_vertex(int n, int s, int r) { return r * (n + 1) + s; }

std::vector<int> grid_row(int n, int r, int s0, int s1) {
  std::vector<int> c;
  for (int s = s0; s <= s1; ++s) c.push_back(grid_vertex(n, s, r));
  return c;
}

std::vector<int> grid_column(int n, int s, int r0, int r1) {
  std::vector<int> c;
  for (int r = r0; r <= r1; ++r) c.push_back(grid_vertex(n, s, r));
  return c;
}

std::vector<int> grid_hexagon(int n, int s0, int r0, int k) {
  const int steps[6][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1}, {0, -1}};
  std::vector<int> c;
  int s = s0, r = r0;
  for (const auto& d : steps)
    for (int i = 0; i < k; ++i) {
      c.push_back(grid_vertex(n, s, r));
      s += d[0];
      r += d[1];
    }
  return c;
}

cuv::MeshInput irregular_planar_grid(int n, unsigned seed) {
  cuv::MeshInput in = grid(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  for (int r = 1; r < n; ++r)
    for (int s = 1; s < n; ++s) {
      in.vertices(r * (n + 1) + s, 0) += jitter(rng);
      in.vertices(r * (n + 1) + s, 1) += jitter(rng);
    }
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  for (Eigen::Index i = 0; i < in.vertices.rows(); ++i)
    in.vertices.row(i) = (R * in.vertices.row(i).transpose()).transpose() + Eigen::RowVector3d(5, -2, 1);
  return in;
}

cuv::MeshInput cylinder_patch(int n, double radius, double sweep) {
  cuv::MeshInput in = grid(n);
  for (Eigen::Index i = 0; i < in.vertices.rows(); ++i) {
    const double a = in.vertices(i, 0) * sweep, y = in.vertices(i, 1);
    in.vertices.row(i) << radius * std::sin(a), y, radius * (1 - std::cos(a));
  }
  return in;
}

cuv::MeshInput open_tube_with_seam(int rings, int sectors) {
  cuv::MeshInput in;
  in.vertices.resize((rings + 1) * sectors, 3);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * M_PI * s / sectors;
      in.vertices.row(r * sectors + s) << std::cos(a), std::sin(a), 2.0 * r / rings;
    }
  // (sector, ring) counter-clockwise seen from outside the tube
  auto T = lattice(rings, sectors, true);
  for (auto& t : T) std::swap(t[1], t[2]);
  in.triangles = to_triangles(T);
  in.seams.resize(rings, 2);
  for (int r = 0; r < rings; ++r) in.seams.row(r) << r * sectors, (r + 1) * sectors;
  return in;
}

cuv::MeshInput cone_patch(int n, double half_angle, double sweep) {
  cuv::MeshInput in = grid(n);
  for (Eigen::Index i = 0; i < in.vertices.rows(); ++i) {
    const double a = in.vertices(i, 0) * sweep, t = 0.5 + in.vertices(i, 1);  // slant distance
    const double rho = t * std::sin(half_angle), z = t * std::cos(half_angle);
    in.vertices.row(i) << rho * std::cos(a), rho * std::sin(a), -z;
  }
  return in;
}

cuv::MeshInput planar_annulus(int rings, int sectors) {
  cuv::MeshInput in;
  in.vertices.resize((rings + 1) * sectors, 3);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * M_PI * s / sectors, rho = 1.0 + r / double(rings);
      in.vertices.row(r * sectors + s) << rho * std::cos(a), rho * std::sin(a), 0;
    }
  in.triangles = to_triangles(lattice(rings, sectors, true));
  // lattice() runs sectors counter-clockwise and rings outwards: faces point down; flip.
  for (Eigen::Index f = 0; f < in.triangles.rows(); ++f) std::swap(in.triangles(f, 1), in.triangles(f, 2));
  return in;
}

cuv::MeshInput spherical_band(int rings, int sectors) {
  cuv::MeshInput in = planar_annulus(rings, sectors);
  for (Eigen::Index i = 0; i < in.vertices.rows(); ++i) {
    const Eigen::Vector3d p = in.vertices.row(i);
    const double polar = 0.3 + 0.5 * (p.head<2>().norm() - 1.0), a = std::atan2(p.y(), p.x());
    in.vertices.row(i) << std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), std::cos(polar);
  }
  return in;
}

cuv::MeshInput mushroom(int sectors, std::vector<int>& underside) {
  constexpr int kSteps = 8;
  std::vector<Eigen::Vector2d> profile;  // (radius, height) of each ring, from the top
  for (int k = 1; k <= kSteps; ++k) {
    const double t = k * M_PI / (2 * kSteps);
    profile.emplace_back(1.2 * std::sin(t), 1 - 0.4 * (1 - std::cos(t)));
  }
  for (int k = 1; k <= kSteps; ++k) profile.emplace_back(1.2 - 0.1 * k, 0.6 + 0.15 * k / kSteps);
  for (int k = 1; k <= kSteps; ++k) profile.emplace_back(0.4 - 0.1 * k / kSteps, 0.75 - 1.25 * k / kSteps);
  const int rings = static_cast<int>(profile.size()), pole = rings * sectors;
  cuv::MeshInput in;
  in.vertices.resize(pole + 1, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * M_PI * s / sectors;
      in.vertices.row(r * sectors + s) << profile[r].x() * std::cos(a), profile[r].x() * std::sin(a), profile[r].y();
    }
  in.vertices.row(pole) << 0, 0, 1;
  auto T = lattice(rings - 1, sectors, true);
  for (auto& t : T) std::swap(t[1], t[2]);  // (facing out of the cap)
  for (int s = 0; s < sectors; ++s) T.push_back({pole, s, (s + 1) % sectors});
  in.triangles = to_triangles(T);
  underside.clear();
  for (int s = 0; s < sectors; ++s) underside.push_back((kSteps + 4) * sectors + s);
  return in;
}

cuv::MeshInput sphere_with_hole(int rings, int sectors, double hole) {
  cuv::MeshInput in;
  in.vertices.resize(rings * sectors + 1, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double polar = hole + (M_PI - hole) * r / rings, a = 2 * M_PI * s / sectors;
      in.vertices.row(r * sectors + s) << std::sin(polar) * std::cos(a),
          std::sin(polar) * std::sin(a), std::cos(polar);
    }
  in.vertices.row(rings * sectors) << 0, 0, -1;
  std::vector<std::array<int, 3>> T;
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const int a = r * sectors + s, b = r * sectors + (s + 1) % sectors;
      const int c = (r + 1) * sectors + (s + 1) % sectors, d = (r + 1) * sectors + s;
      T.push_back({a, d, c});
      T.push_back({a, c, b});
    }
  for (int s = 0; s < sectors; ++s)
    T.push_back({(rings - 1) * sectors + s, rings * sectors, (rings - 1) * sectors + (s + 1) % sectors});
  in.triangles = to_triangles(T);
  return in;
}

cuv::MeshInput octahedron() {
  cuv::MeshInput in;
  in.vertices.resize(6, 3);
  in.vertices << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  in.triangles = to_triangles({{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                               {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  return in;
}

cuv::MeshInput torus(int rings, int sectors) {
  cuv::MeshInput in;
  in.vertices.resize(rings * sectors, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const double a = 2 * M_PI * s / sectors, b = 2 * M_PI * r / rings;
      const double rho = 2 + 0.7 * std::cos(b);
      in.vertices.row(r * sectors + s) << rho * std::cos(a), rho * std::sin(a), 0.7 * std::sin(b);
    }
  std::vector<std::array<int, 3>> T;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sectors; ++s) {
      const int a = r * sectors + s, b = r * sectors + (s + 1) % sectors;
      const int c = ((r + 1) % rings) * sectors + (s + 1) % sectors, d = ((r + 1) % rings) * sectors + s;
      T.push_back({a, b, c});
      T.push_back({a, c, d});
    }
  in.triangles = to_triangles(T);
  return in;
}

}  // namespace cuv_test
