#include "constraint_fixtures.h"

#include <cmath>

#include "mesh_fixtures.h"

namespace cuv_test {

cuv::MeshInput bumpy_grid(int n) {
  return grid(n, [](double x, double y) {
    const double rho2 = ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) / 0.09;
    return rho2 < 1 ? 0.3 * std::pow(1 - rho2, 3) : 0.0;
  });
}

cuv::Constraint line(std::vector<int> vertices, char axis) {
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Line;
  c.vertices = std::move(vertices);
  c.axis = axis;
  return c;
}

cuv::Constraint closed_chain(cuv::ConstraintType type, std::vector<int> vertices) {
  cuv::Constraint c;
  c.type = type;
  c.vertices = std::move(vertices);
  c.closed = true;
  return c;
}

cuv::Constraint circle(std::vector<int> vertices) {
  return closed_chain(cuv::ConstraintType::Circle, std::move(vertices));
}

cuv::Constraint closed_shape(std::vector<int> vertices) {
  return closed_chain(cuv::ConstraintType::Shape, std::move(vertices));
}

cuv::Constraint angle(int a, int b, int c, int d, double degrees) {
  cuv::Constraint out;
  out.type = cuv::ConstraintType::Angle;
  out.edges = {{{a, b}, {c, d}}};
  out.degrees = degrees;
  return out;
}

cuv::Constraint pin(int vertex, double u, double v) {
  cuv::Constraint c;
  c.type = cuv::ConstraintType::Pin;
  c.vertex = vertex;
  c.uv = Eigen::Vector2d(u, v);
  return c;
}

std::vector<cuv::Constraint> conflicting_angles(int a, int b, int c, int d, int e, int f) {
  return {angle(a, b, c, d, 90), angle(c, d, e, f, 90), angle(a, b, e, f, 45)};
}

cuv::MeshInput side_by_side(const cuv::MeshInput& first, const cuv::MeshInput& second) {
  const int n = static_cast<int>(first.vertices.rows()), m = static_cast<int>(first.triangles.rows());
  cuv::MeshInput out;
  out.vertices.resize(n + second.vertices.rows(), 3);
  out.triangles.resize(m + second.triangles.rows(), 3);
  out.vertices << first.vertices, second.vertices.rowwise() + Eigen::RowVector3d(2, 0, 0);
  out.triangles << first.triangles, second.triangles.array() + n;
  out.constraints = first.constraints;
  for (cuv::Constraint c : second.constraints) {
    for (int& v : c.vertices) v += n;
    for (int& f : c.faces) f += m;
    for (auto& edge : c.edges)
      for (int& v : edge) v += n;
    if (c.vertex >= 0) c.vertex += n;
    out.constraints.push_back(c);
  }
  return out;
}

}  // namespace cuv_test
