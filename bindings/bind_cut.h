#pragma once
#include <pybind11/pybind11.h>

namespace cuv_py {
void bind_cut(pybind11::module_& m);
}
