#include "convert.h"

#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "cuv/errors.h"
#include "cuv/io/constraint_file.h"
#include "cuv/io/constraints_json.h"

namespace cuv_py {
namespace {

// A (rows, cols) array of T, converted (a copy only if dtype/order differ).
template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> as_table(const py::object& obj,
                                                                   int cols,
                                                                   const char* name) {
  auto arr = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr) throw cuv::InputError(std::string(name) + " must be a numeric array");
  if (arr.size() == 0) {  // an empty list arrives as shape (0,)
    return py::array_t<T, py::array::c_style | py::array::forcecast>(
        std::vector<py::ssize_t>{0, static_cast<py::ssize_t>(cols)});
  }
  if (arr.ndim() != 2 || arr.shape(1) != cols) {
    throw cuv::InputError(std::string(name) + " must have shape (n, " + std::to_string(cols) +
                          ")");
  }
  return arr;
}

template <typename Matrix, typename T>
Matrix to_matrix(const py::array_t<T, py::array::c_style | py::array::forcecast>& arr) {
  Matrix M(arr.shape(0), arr.shape(1));
  std::copy(arr.data(), arr.data() + arr.size(), M.data());
  return M;
}

// A (rows, cols) table of vertex indices. Only integer arrays are taken as
// they are; a float array is taken when every value is a whole number, and
// booleans, fractions, non-finite numbers and values beyond int32 are refused
// naming the row ("face 3 has index 7.5, not an integer"), where a cast
// would have truncated or wrapped them silently. Negative and too-large
// indices within int32 reach the library, whose message names them.
template <typename Matrix>
Matrix index_table(const py::object& obj, int cols, const char* name, const char* row_name) {
  py::array arr = py::array::ensure(obj);
  if (!arr) throw cuv::InputError(std::string(name) + " must be a numeric array");
  if (arr.size() == 0) return Matrix(0, cols);
  if (arr.ndim() != 2 || arr.shape(1) != cols) {
    throw cuv::InputError(std::string(name) + " must have shape (n, " + std::to_string(cols) +
                          ")");
  }
  const char kind = arr.dtype().kind();
  auto where = [&](py::ssize_t r, const std::string& value) {
    return std::string(row_name) + " " + std::to_string(r) + " has index " + value;
  };
  Matrix M(arr.shape(0), cols);
  if (kind == 'b') {
    const bool first = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(arr).data()[0];
    throw cuv::InputError(where(0, first ? "True" : "False") + ", not an integer (" + name +
                          " holds booleans, not vertex indices)");
  }
  if (kind == 'i' || kind == 'u') {
    auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(arr);
    if (!wide) throw cuv::InputError(std::string(name) + " must be a numeric array");
    const long long* v = wide.data();
    for (py::ssize_t k = 0; k < wide.size(); ++k) {
      if (v[k] < INT_MIN || v[k] > INT_MAX)
        throw cuv::InputError(where(k / cols, std::to_string(v[k])) + ", out of range for a vertex index");
      M.data()[k] = static_cast<int>(v[k]);
    }
    return M;
  }
  if (kind == 'f') {
    auto real = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
    if (!real) throw cuv::InputError(std::string(name) + " must be a numeric array");
    const double* v = real.data();
    for (py::ssize_t k = 0; k < real.size(); ++k) {
      const std::string text = py::repr(py::float_(v[k])).cast<std::string>();
      if (!std::isfinite(v[k]) || v[k] != std::floor(v[k]))
        throw cuv::InputError(where(k / cols, text) + ", not an integer");
      if (v[k] < INT_MIN || v[k] > INT_MAX)
        throw cuv::InputError(where(k / cols, text) + ", out of range for a vertex index");
      M.data()[k] = static_cast<int>(v[k]);
    }
    return M;
  }
  throw cuv::InputError(std::string(name) + " must be an array of integer vertex indices, not dtype " +
                        py::str(arr.dtype()).cast<std::string>());
}

// Python value -> JSON, so constraints and options go through the same
// parser (and give the same messages) as the CLI's constraint file. `what`
// names the argument in the one error of its own.
nlohmann::json to_json(const py::handle& obj, const char* what) {
  if (obj.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(obj)) return obj.cast<bool>();
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::dict>(obj)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : obj.cast<py::dict>()) out[py::str(item.first).cast<std::string>()] = to_json(item.second, what);
    return out;
  }
  const bool array = py::isinstance<py::array>(obj) && obj.cast<py::array>().ndim() > 0;
  if (array || py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    nlohmann::json out = nlohmann::json::array();
    for (auto item : obj) out.push_back(to_json(item, what));
    return out;
  }
  if (py::isinstance<py::float_>(obj)) return obj.cast<double>();
  if (py::hasattr(obj, "__index__")) return obj.cast<long long>();  // int, numpy integers
  if (py::hasattr(obj, "__float__")) return obj.cast<double>();
  throw cuv::InputError(std::string(what) + ": cannot read a value of type " +
                        py::str(obj.get_type().attr("__name__")).cast<std::string>());
}

}  // namespace

std::vector<cuv::Constraint> constraints_from_list(const py::handle& constraints) {
  return cuv::constraints_from_json(to_json(constraints, "constraints"));
}

cuv::MeshInput mesh_input_from_arrays(const py::object& vertices, const py::object& triangles,
                                      const py::object& seams) {
  cuv::MeshInput in;
  in.vertices = to_matrix<cuv::MatX3d>(as_table<double>(vertices, 3, "vertices"));
  in.triangles = index_table<cuv::MatX3i>(triangles, 3, "triangles", "face");
  in.seams = index_table<cuv::MatX2i>(seams, 2, "seams", "seam");
  return in;
}

// Through the CLI's parser of the case file's "options": the same keys,
// checks and messages ("unwrap(): "options.max_iterations" must be ...").
cuv::Options options_from_dict(const py::dict& options) {
  return cuv::parse_case_file(nlohmann::json{{"options", to_json(options, "options")}}, "unwrap()").options;
}

py::dict result_to_dict(const cuv::Result& r) {
  const py::ssize_t m = static_cast<py::ssize_t>(r.island_of_face.size());
  py::array_t<double> uv({m, py::ssize_t(3), py::ssize_t(2)});
  std::copy(r.uv.data(), r.uv.data() + r.uv.size(), uv.mutable_data());

  py::list islands;
  for (const auto& i : r.islands) {
    py::dict d;
    d["faces"] = i.faces;
    d["boundary_loops"] = i.boundary_loops;
    d["iterations"] = i.iterations;
    d["flipped"] = i.flipped;
    d["stage"] = i.stage;
    d["refine_iterations"] = i.refine_iterations;
    d["energy_before"] = i.energy_before;
    d["energy_after"] = i.energy_after;
    islands.append(d);
  }
  py::dict distortion;
  distortion["conformal"] = r.distortion.conformal;
  distortion["isometric"] = r.distortion.isometric;
  py::dict timings;
  for (const auto& [stage, seconds] : r.timings) timings[py::str(stage)] = seconds;

  py::dict out;
  out["uv"] = uv;
  out["island_of_face"] = py::array_t<int>(m, r.island_of_face.data());
  out["islands"] = islands;
  out["flipped_faces"] =
      py::array_t<int>(static_cast<py::ssize_t>(r.flipped_faces.size()), r.flipped_faces.data());
  out["iterations"] = r.iterations;
  py::list constraints;
  for (const auto& c : r.constraints) {
    py::dict d;
    d["type"] = c.type;
    d["residual"] = c.residual;
    d["satisfied"] = c.satisfied;
    constraints.append(d);
  }
  out["constraints"] = constraints;
  out["distortion"] = distortion;
  out["timings"] = timings;
  return out;
}

}  // namespace cuv_py
