#pragma once
// The two ways the library fails. Never an abort: Blender hosts this code.
//   InputError  - the mesh, seams or constraints are wrong; the message names
//                 the face / edge / vertex / island / constraint by index.
//   SolverError - a numerical stage failed (CHOLMOD / SPQR status, non-finite
//                 values); the message names the stage and the island.

#include <stdexcept>
#include <string>

namespace cuv {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cuv
