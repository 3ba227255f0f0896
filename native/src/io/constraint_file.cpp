#include "cuv/io/constraint_file.h"

#include "cuv/errors.h"
#include "cuv/injectivity.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cuv {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw InputError(origin + ": " + what);
}

std::string quoted(const std::string& json_path) { return "\"" + json_path + "\""; }

bool fits_int(const json& value) {
  if (value.is_number_unsigned()) return value.get<json::number_unsigned_t>() <= INT_MAX;
  if (value.is_number_integer()) {
    const auto v = value.get<json::number_integer_t>();
    return v >= INT_MIN && v <= INT_MAX;
  }
  return false;  // floats (even 3.0), booleans, strings, ...
}

int non_negative_int(const json& value, const std::string& origin, const std::string& key) {
  if (!fits_int(value) || value.get<long long>() < 0) {
    fail(origin, quoted(key) + " must be a non-negative integer");
  }
  return value.get<int>();
}

MatX2i parse_seams(const json& seams, const std::string& origin) {
  if (!seams.is_array()) fail(origin, quoted("seams") + " must be an array of [a, b] vertex pairs");
  MatX2i out(static_cast<Eigen::Index>(seams.size()), 2);
  for (size_t i = 0; i < seams.size(); ++i) {
    const json& pair = seams[i];
    if (!pair.is_array() || pair.size() != 2 || !fits_int(pair[0]) || !fits_int(pair[1])) {
      fail(origin, quoted("seams[" + std::to_string(i) + "]") +
                       " must be a pair of integer vertex indices [a, b]");
    }
    out(static_cast<Eigen::Index>(i), 0) = pair[0].get<int>();
    out(static_cast<Eigen::Index>(i), 1) = pair[1].get<int>();
  }
  return out;
}

Options parse_options(const json& options, const std::string& origin) {
  if (!options.is_object()) fail(origin, quoted("options") + " must be an object");
  Options out;
  for (const auto& item : options.items()) {
    const std::string key = "options." + item.key();
    const json& value = item.value();
    if (item.key() == "max_iterations") {
      out.max_iterations = non_negative_int(value, origin, key);
    } else if (item.key() == "threads") {
      out.threads = non_negative_int(value, origin, key);
    } else if (item.key() == "flip_weight_increment") {
      if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>())) {
        fail(origin, quoted(key) + " must be a positive number");
      }
      out.flip_weight_increment = value.get<double>();
    } else if (item.key() == "reweighting") {
      if (!value.is_string() || !parse_reweighting(value.get<std::string>(), out.reweighting)) {
        fail(origin, quoted(key) +
                         " must be \"additive\", \"multiplicative\" or \"neighbourhood\"");
      }
    } else if (item.key() == "memory_limit_mb") {
      if (!value.is_number() || !(value.get<double>() >= 0) || !std::isfinite(value.get<double>())) {
        fail(origin, quoted(key) + " must be a non-negative number (0: no limit)");
      }
      out.memory_limit_mb = value.get<double>();
    } else if (item.key() == "refine_iterations") {
      out.refine_iterations = non_negative_int(value, origin, key);
    } else if (item.key() == "untangle_iterations") {
      out.untangle_iterations = non_negative_int(value, origin, key);
    } else if (item.key() == "refine" || item.key() == "minimize_distortion") {
      if (!value.is_boolean()) fail(origin, quoted(key) + " must be true or false");
      (item.key() == "refine" ? out.refine : out.minimize_distortion) = value.get<bool>();
    } else {
      fail(origin, "unknown key " + quoted(key) +
                       " (expected max_iterations, reweighting, flip_weight_increment, threads, refine, "
                       "minimize_distortion, refine_iterations, untangle_iterations, memory_limit_mb)");
    }
  }
  return out;
}

}  // namespace

CaseFile parse_case_file(const json& document, const std::string& origin) {
  if (!document.is_object()) {
    fail(origin, "the top level must be an object with \"seams\", \"constraints\", \"options\"");
  }
  CaseFile out;
  for (const auto& item : document.items()) {
    if (item.key() == "seams") {
      out.seams = parse_seams(item.value(), origin);
    } else if (item.key() == "constraints") {
      if (!item.value().is_array()) fail(origin, quoted("constraints") + " must be an array");
      out.constraints = item.value();
    } else if (item.key() == "options") {
      out.options = parse_options(item.value(), origin);
    } else {
      fail(origin, "unknown key " + quoted(item.key()) + " (expected seams, constraints, options)");
    }
  }
  return out;
}

CaseFile read_case_file(const std::string& path) {
  const std::string origin = "constraint file " + path;
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(origin, std::string("cannot open file (") + std::strerror(errno) + ")");
  std::stringstream text;
  text << in.rdbuf();
  json document;
  try {
    document = json::parse(text.str());
  } catch (const json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ...";
    // keep the readable part with the position.
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    fail(origin, "not valid JSON: " + what);
  }
  return parse_case_file(document, origin);
}

}  // namespace cuv
