#pragma once
// JSON <-> Constraint, shared by the CLI (constraint file) and the Python
// module (its list of dicts goes through JSON), so both give the same errors.

#include <vector>

#include <nlohmann/json.hpp>

#include "cuv/constraints.h"

namespace cuv {

// `constraints` is the file's "constraints" array. Throws InputError naming
// the constraint and the key: unknown type or key, wrong types, missing keys.
std::vector<Constraint> constraints_from_json(const nlohmann::json& constraints);

}  // namespace cuv
