#include "convert.h"

#include <string>
#include <vector>

#include "cuv/errors.h"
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

// Python value -> JSON, so constraints go through the same parser (and give
// the same messages) as the CLI's constraint file.
nlohmann::json to_json(const py::handle& obj) {
  if (obj.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(obj)) return obj.cast<bool>();
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::dict>(obj)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : obj.cast<py::dict>()) out[py::str(item.first).cast<std::string>()] = to_json(item.second);
    return out;
  }
  const bool array = py::isinstance<py::array>(obj) && obj.cast<py::array>().ndim() > 0;
  if (array || py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    nlohmann::json out = nlohmann::json::array();
    for (auto item : obj) out.push_back(to_json(item));
    return out;
  }
  if (py::isinstance<py::float_>(obj)) return obj.cast<double>();
  if (py::hasattr(obj, "__index__")) return obj.cast<long long>();  // int, numpy integers
  if (py::hasattr(obj, "__float__")) return obj.cast<double>();
  throw cuv::InputError("constraints: cannot read a value of type " +
                        py::str(obj.get_type().attr("__name__")).cast<std::string>());
}

}  // namespace

std::vector<cuv::Constraint> constraints_from_list(const py::handle& constraints) {
  return cuv::constraints_from_json(to_json(constraints));
}

cuv::MeshInput mesh_input_from_arrays(const py::object& vertices, const py::object& triangles,
                                      const py::object& seams) {
  cuv::MeshInput in;
  in.vertices = to_matrix<cuv::MatX3d>(as_table<double>(vertices, 3, "vertices"));
  in.triangles = to_matrix<cuv::MatX3i>(as_table<int>(triangles, 3, "triangles"));
  in.seams = to_matrix<cuv::MatX2i>(as_table<int>(seams, 2, "seams"));
  return in;
}

cuv::Options options_from_dict(const py::dict& options) {
  cuv::Options o;
  for (auto item : options) {
    const std::string key = py::str(item.first);
    try {
      if (key == "max_iterations") {
        o.max_iterations = item.second.cast<int>();
        if (o.max_iterations < 0) throw py::cast_error();
      } else if (key == "flip_weight_increment") {
        o.flip_weight_increment = item.second.cast<double>();
        if (!(o.flip_weight_increment > 0)) throw py::cast_error();
      } else if (key == "refine" || key == "minimize_distortion") {
        if (!py::isinstance<py::bool_>(item.second)) throw py::cast_error();
        (key == "refine" ? o.refine : o.minimize_distortion) = item.second.cast<bool>();
      } else if (key == "refine_iterations") {
        o.refine_iterations = item.second.cast<int>();
        if (o.refine_iterations < 0) throw py::cast_error();
      } else if (key == "threads") {
        o.threads = item.second.cast<int>();
        if (o.threads < 0) throw py::cast_error();
      } else {
        throw cuv::InputError("options: unknown key \"" + key + "\"");
      }
    } catch (const py::cast_error&) {
      throw cuv::InputError("options: \"" + key + "\" has a wrong type or value");
    }
  }
  return o;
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
