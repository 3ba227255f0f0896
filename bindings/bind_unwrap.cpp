#include "bind_unwrap.h"

#include <memory>

#include "convert.h"
#include "cuv/cancel.h"
#include "cuv/island_cache.h"

namespace cuv_py {

void bind_unwrap(py::module_& m) {
  py::class_<cuv::SolveControl, std::shared_ptr<cuv::SolveControl>>(
      m, "CancelToken",
      "Cancels an unwrap running on another thread: pass it as unwrap(..., cancel=token)\n"
      "and call token.set() from any thread; unwrap then raises Cancelled. Also reports\n"
      "progress (islands done, islands total). Like threading.Event: set, clear, is_set.")
      .def(py::init<>())
      .def("set", [](cuv::SolveControl& c) { c.cancel = true; }, "Ask the solve to stop.")
      .def("clear", [](cuv::SolveControl& c) { c.cancel = false; }, "Forget a set().")
      .def("is_set", [](const cuv::SolveControl& c) { return c.cancel.load(); })
      .def_property_readonly("cancelled", [](const cuv::SolveControl& c) { return c.cancel.load(); })
      .def_property_readonly(
          "progress",
          [](const cuv::SolveControl& c) {
            return py::make_tuple(c.islands_done.load(), c.islands_total.load());
          },
          "(islands solved, islands in all) of the running or last solve.");

  py::class_<cuv::IslandCache, std::shared_ptr<cuv::IslandCache>>(
      m, "IslandCache",
      "Islands solved by unwraps of one mesh: pass the same cache to each unwrap(..., cache=c)\n"
      "of that mesh, and an island whose triangles, positions, constraints and options are\n"
      "those of an island solved before gets that solution again instead of a new solve\n"
      "(its report's timings then count nothing for it). Holds at most budget_mb of keys\n"
      "and solutions, dropping the oldest.")
      .def(py::init([](double budget_mb) {
             if (!(budget_mb > 0)) throw cuv::InputError("budget_mb must be positive");
             return std::make_shared<cuv::IslandCache>(static_cast<size_t>(budget_mb * 1024 * 1024));
           }),
           py::arg("budget_mb") = 512.0)
      .def_property_readonly("reused", &cuv::IslandCache::reused, "Solutions handed out again, in all.")
      .def("__len__", &cuv::IslandCache::size, "Solutions held.");

  m.def(
      "unwrap",
      [](const py::object& vertices, const py::object& triangles, const py::object& seams,
         const py::list& constraints, const py::dict& options, const py::object& cancel,
         const py::object& cache) {
        cuv::MeshInput input = mesh_input_from_arrays(vertices, triangles, seams);
        input.constraints = constraints_from_list(constraints);
        cuv::Options opts = options_from_dict(options);
        std::shared_ptr<cuv::SolveControl> control;  // kept alive through the solve
        if (!cancel.is_none()) {
          if (!py::isinstance<cuv::SolveControl>(cancel))
            throw cuv::InputError("cancel must be a cuv_native.CancelToken or None");
          control = cancel.cast<std::shared_ptr<cuv::SolveControl>>();
          opts.control = control.get();
        }
        std::shared_ptr<cuv::IslandCache> kept;  // the same
        if (!cache.is_none()) {
          if (!py::isinstance<cuv::IslandCache>(cache))
            throw cuv::InputError("cache must be a cuv_native.IslandCache or None");
          kept = cache.cast<std::shared_ptr<cuv::IslandCache>>();
          opts.cache = kept.get();
        }
        cuv::Result result;
        {
          py::gil_scoped_release release;  // the solve touches no Python object
          result = cuv::unwrap(input, opts);
        }
        return result_to_dict(result);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("seams"),
      py::arg("constraints") = py::list(), py::arg("options") = py::dict(),
      py::arg("cancel") = py::none(), py::arg("cache") = py::none(),
      "Unwraps a triangle mesh by the two-step constrained method.\n\n"
      "vertices (n,3) float64, triangles (m,3) int32 (counter-clockwise), seams (k,2) int32\n"
      "vertex pairs. Returns a dict with 'uv' (m,3,2) per corner and the report fields.\n"
      "options may hold memory_limit_mb (0: none). cancel: a CancelToken, or None.\n"
      "cache: an IslandCache shared by the unwraps of this mesh, or None.\n"
      "Raises InputError (ValueError) for bad input (its 'also': the messages of the\n"
      "other faults the same call found, a list of str), SolverError (RuntimeError),\n"
      "MemoryLimitError (a SolverError and a MemoryError) over memory_limit_mb, and\n"
      "Cancelled when the token was set.");
}

}  // namespace cuv_py
