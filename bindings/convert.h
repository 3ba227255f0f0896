#pragma once
// numpy / dict <-> cuv structures. Shape and dtype errors name the argument.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "cuv/options.h"
#include "cuv/result.h"
#include "cuv/unwrap.h"

namespace cuv_py {

namespace py = pybind11;

cuv::MeshInput mesh_input_from_arrays(const py::object& vertices, const py::object& triangles,
                                      const py::object& seams);
std::vector<cuv::Constraint> constraints_from_list(const py::handle& constraints);
cuv::Options options_from_dict(const py::dict& options);
py::dict result_to_dict(const cuv::Result& result);

}  // namespace cuv_py
