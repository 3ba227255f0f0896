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

}  // namespace cuv_test
