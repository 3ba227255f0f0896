#include "cuv/constraints.h"

namespace cuv {

const char* type_name(ConstraintType type) {
  switch (type) {
    case ConstraintType::Line: return "line";
    case ConstraintType::Circle: return "circle";
    case ConstraintType::Angle: return "angle";
    case ConstraintType::Shape: return "shape";
    case ConstraintType::Region: return "region";
    case ConstraintType::Pin: return "pin";
  }
  return "?";
}

std::string describe_constraint(int index, const Constraint& c) {
  return "constraint " + std::to_string(index) + " (" + type_name(c.type) + ")";
}

}  // namespace cuv
