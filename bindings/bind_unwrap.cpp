#include "bind_unwrap.h"

#include "convert.h"

namespace cuv_py {

void bind_unwrap(py::module_& m) {
  m.def(
      "unwrap",
      [](const py::object& vertices, const py::object& triangles, const py::object& seams,
         const py::list& constraints, const py::dict& options) {
        cuv::MeshInput input = mesh_input_from_arrays(vertices, triangles, seams);
        input.constraints = constraints_from_list(constraints);
        const cuv::Options opts = options_from_dict(options);
        cuv::Result result;
        {
          py::gil_scoped_release release;  // the solve touches no Python object
          result = cuv::unwrap(input, opts);
        }
        return result_to_dict(result);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("seams"),
      py::arg("constraints") = py::list(), py::arg("options") = py::dict(),
      "Unwraps a triangle mesh by the two-step constrained method.\n\n"
      "vertices (n,3) float64, triangles (m,3) int32 (counter-clockwise), seams (k,2) int32\n"
      "vertex pairs. Returns a dict with 'uv' (m,3,2) per corner and the report fields.\n"
      "Raises InputError (ValueError) for bad input, SolverError (RuntimeError).");
}

}  // namespace cuv_py
