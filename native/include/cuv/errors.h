#pragma once
// The two ways the library fails. Never an abort: Blender hosts this code.
//   InputError  - the mesh, seams or constraints are wrong; the message names
//                 the face / edge / vertex / island / constraint by index.
//   SolverError - a numerical stage failed (CHOLMOD / SPQR status, non-finite
//                 values); the message names the stage and the island.

#include <stdexcept>
#include <string>
#include <vector>

namespace cuv {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
  // The messages of the other faults that the same pass found (other
  // islands, other constraints, further conflicts), so that a caller can
  // answer them all before it solves again. what() is the first fault.
  std::vector<std::string> also;
};

// Throws the first of `errors` with the others' messages (and their own
// `also`) in its `also`; returns if there are none.
void throw_together(const std::vector<InputError>& errors);

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cuv

namespace cuv {

// The caller cancelled the solve (cuv/cancel.h): nothing is returned.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The solve would need more memory than Options::memory_limit_mb allows;
// raised from an estimate before the allocation. The message names the
// island, the estimate and the limit.
class MemoryLimitError : public SolverError {
 public:
  using SolverError::SolverError;
};

}  // namespace cuv
