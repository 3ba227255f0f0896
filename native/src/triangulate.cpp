#include "cuv/triangulate.h"

#include "cuv/errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace cuv {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Triangle corners as positions 0..k-1 inside one polygon.
using LocalTriangle = std::array<int, 3>;

void fan(int first, const std::vector<int>& next, std::vector<LocalTriangle>& out) {
  for (int j = next[first]; next[j] != first; j = next[j]) out.push_back({first, j, next[j]});
}

// Ear clipping of a simple polygon given counter-clockwise in 2D. Only
// non-convex ("reflex" or flat) vertices can lie inside an ear, so only they
// are tested; convex vertices never turn reflex when a neighbour is clipped,
// which keeps convex polygons linear. Falls back to a fan of what is left if
// no ear is found (self-intersecting or degenerate input).
std::vector<LocalTriangle> clip_ears(const std::vector<Vec2>& q, double eps) {
  const int k = static_cast<int>(q.size());
  std::vector<int> prev(k), next(k);
  for (int i = 0; i < k; ++i) {
    prev[i] = (i + k - 1) % k;
    next[i] = (i + 1) % k;
  }
  auto convex = [&](int i) { return cross(q[prev[i]], q[i], q[next[i]]) > eps; };
  std::vector<char> reflex(k), listed(k);
  std::vector<int> reflex_list;
  auto update = [&](int i) {
    reflex[i] = !convex(i);
    if (reflex[i] && !listed[i]) {
      listed[i] = 1;
      reflex_list.push_back(i);
    }
  };
  for (int i = 0; i < k; ++i) update(i);

  std::vector<char> alive(k, 1);
  auto inside = [&](const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return cross(a, b, p) >= -eps && cross(b, c, p) >= -eps && cross(c, a, p) >= -eps;
  };
  auto is_ear = [&](int i) {
    if (reflex[i]) return false;
    const int a = prev[i], c = next[i];
    for (int j : reflex_list) {
      if (!alive[j] || !reflex[j] || j == a || j == c) continue;
      if (inside(q[j], q[a], q[i], q[c])) return false;
    }
    return true;
  };

  std::vector<LocalTriangle> out;
  out.reserve(k - 2);
  int remaining = k, i = 0;
  while (remaining > 3) {
    bool found = false;
    for (int tries = 0; tries < remaining; ++tries, i = next[i]) {
      if (is_ear(i)) {
        found = true;
        break;
      }
    }
    if (!found) {
      fan(i, next, out);
      return out;
    }
    const int a = prev[i], c = next[i];
    out.push_back({a, i, c});
    alive[i] = 0;
    next[a] = c;
    prev[c] = a;
    update(a);
    update(c);
    --remaining;
    i = c;
  }
  out.push_back({prev[i], i, next[i]});
  return out;
}

// Triangles of one polygon in its own corner numbering.
std::vector<LocalTriangle> triangulate_polygon(const MatX3d& vertices,
                                               const std::vector<int>& face) {
  const int k = static_cast<int>(face.size());
  if (k == 3) return {{0, 1, 2}};

  Vec3 centre = Vec3::Zero();
  for (int v : face) centre += vertices.row(v).transpose();
  centre /= k;
  // Newell's normal: robust best-fit plane normal of a non-planar polygon,
  // pointing so that the polygon runs counter-clockwise around it.
  Vec3 normal = Vec3::Zero();
  double scale = 0;
  for (int i = 0; i < k; ++i) {
    const Vec3 p = vertices.row(face[i]).transpose() - centre;
    const Vec3 n = vertices.row(face[(i + 1) % k]).transpose() - centre;
    normal += p.cross(n);
    scale = std::max(scale, p.norm());
  }
  std::vector<int> next(k);
  for (int i = 0; i < k; ++i) next[i] = (i + 1) % k;
  std::vector<LocalTriangle> out;
  if (!(normal.norm() > 1e-14 * scale * scale)) {
    fan(0, next, out);  // zero area or non-finite: no plane to clip in
    return out;
  }
  normal.normalize();
  const Vec3 helper = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = normal.cross(helper).normalized();
  const Vec3 e2 = normal.cross(e1);  // e1 x e2 = normal: the polygon is CCW in (e1, e2)
  std::vector<Vec2> q(k);
  for (int i = 0; i < k; ++i) {
    const Vec3 p = vertices.row(face[i]).transpose() - centre;
    q[i] = Vec2(p.dot(e1), p.dot(e2));
  }
  return clip_ears(q, 1e-12 * scale * scale);
}

}  // namespace

Triangulation triangulate(const PolygonMesh& mesh) {
  const int n_faces = static_cast<int>(mesh.faces.size());
  size_t n_triangles = 0;
  for (int f = 0; f < n_faces; ++f) {
    const size_t k = mesh.faces[f].size();
    if (k < 3) throw InputError("face " + std::to_string(f) + " has " + std::to_string(k) + " vertices");
    n_triangles += k - 2;
  }

  Triangulation result;
  result.triangles.resize(static_cast<Eigen::Index>(n_triangles), 3);
  result.face_of_triangle.reserve(n_triangles);
  result.corner_of_triangle.reserve(n_triangles);
  int first_corner = 0;
  Eigen::Index t = 0;
  for (int f = 0; f < n_faces; ++f) {
    const auto& face = mesh.faces[f];
    for (const LocalTriangle& local : triangulate_polygon(mesh.vertices, face)) {
      std::array<int, 3> corners;
      for (int j = 0; j < 3; ++j) {
        result.triangles(t, j) = face[local[j]];
        corners[j] = first_corner + local[j];
      }
      result.face_of_triangle.push_back(f);
      result.corner_of_triangle.push_back(corners);
      ++t;
    }
    first_corner += static_cast<int>(face.size());
  }
  return result;
}

std::vector<int> triangles_of_faces(const Triangulation& triangulation,
                                    const std::vector<int>& faces) {
  // face_of_triangle is non-decreasing, so each face's triangles are one run.
  const auto& owner = triangulation.face_of_triangle;
  const int n_faces = owner.empty() ? 0 : owner.back() + 1;
  std::vector<int> out;
  for (int f : faces) {
    if (f < 0 || f >= n_faces) {
      // the same words as the library's own check (lower_constraints.cpp)
      throw InputError("face " + std::to_string(f) + " is out of range 0.." + std::to_string(n_faces - 1));
    }
    const auto run = std::equal_range(owner.begin(), owner.end(), f);
    for (auto it = run.first; it != run.second; ++it) {
      out.push_back(static_cast<int>(it - owner.begin()));
    }
  }
  return out;
}

MatX2d polygon_corner_uv(const Triangulation& triangulation, const CornerUV& triangle_uv,
                         int corners) {
  const Eigen::Index n_triangles = triangulation.triangles.rows();
  if (triangle_uv.rows() != 3 * n_triangles) {
    throw InputError("uv has " + std::to_string(triangle_uv.rows()) + " rows, expected 3 x " +
                     std::to_string(n_triangles) + " triangles");
  }
  MatX2d uv = MatX2d::Zero(corners, 2);
  std::vector<char> done(static_cast<size_t>(corners), 0);
  for (Eigen::Index t = 0; t < n_triangles; ++t) {
    for (int j = 0; j < 3; ++j) {
      const int c = triangulation.corner_of_triangle[static_cast<size_t>(t)][j];
      if (c < 0 || c >= corners || done[c]) continue;
      uv.row(c) = triangle_uv.row(3 * t + j);
      done[c] = 1;
    }
  }
  return uv;
}

}  // namespace cuv
