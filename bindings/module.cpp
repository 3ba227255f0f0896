// The Python module cuv_native: exceptions and bindings only.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_cut.h"
#include "bind_unwrap.h"
#include "cuv/errors.h"

PYBIND11_MODULE(cuv_native, m) {
  m.doc() = "Constrained UV: the native two-step unwrapper";
  m.attr("__version__") = "0.1.0";
  static PyObject* input_error = pybind11::register_exception<cuv::InputError>(m, "InputError", PyExc_ValueError).ptr();
  // Tried before the plain translator above: the error's `also` (the other
  // faults the same pass found, errors.h) as a list of str on the instance.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cuv::InputError& e) {
      pybind11::object error = pybind11::reinterpret_borrow<pybind11::object>(input_error)(e.what());
      error.attr("also") = pybind11::cast(e.also);
      PyErr_SetObject(input_error, error.ptr());
    }
  });
  pybind11::register_exception<cuv::SolverError>(m, "SolverError", PyExc_RuntimeError);
  // Registered after SolverError, so tried first: a MemoryLimitError is both
  // a SolverError and a MemoryError in Python.
  pybind11::register_exception<cuv::MemoryLimitError>(
      m, "MemoryLimitError",
      pybind11::make_tuple(m.attr("SolverError"), pybind11::handle(PyExc_MemoryError)));
  pybind11::register_exception<cuv::Cancelled>(m, "Cancelled", PyExc_Exception);
  cuv_py::bind_unwrap(m);
  cuv_py::bind_cut(m);
}
