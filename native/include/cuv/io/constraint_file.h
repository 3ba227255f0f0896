#pragma once
// The JSON case file of the CLI (design.md, "Constraint file"):
//   {"seams": [[a, b], ...], "constraints": [...], "options": {...}}
// Every key is optional. Indices are 0-based into the input mesh.

#include "cuv/options.h"
#include "cuv/types.h"

#include <nlohmann/json.hpp>

#include <string>

namespace cuv {

struct CaseFile {
  MatX2i seams;                 // #seams by 2 vertex pairs (range checked by the solver)
  nlohmann::json constraints = nlohmann::json::array();  // raw array, parsed by the constraints stage
  Options options;              // defaults for the keys not given
};

/// Reads and checks a case file. Known option keys: "max_iterations" (integer
/// >= 0), "flip_weight_increment" (number > 0), "threads" (integer >= 0).
/// \throw InputError "constraint file PATH: ..." for a missing file, text that
///        is not JSON (with nlohmann's line/column), an unknown key or a value
///        of the wrong type; the message names the JSON path, e.g.
///        `"options.max_iterations" must be a non-negative integer`.
CaseFile read_case_file(const std::string& path);

/// The same checks on an already parsed document; `origin` starts every
/// error message (read_case_file passes "constraint file PATH").
CaseFile parse_case_file(const nlohmann::json& document, const std::string& origin);

}  // namespace cuv
