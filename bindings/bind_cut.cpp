#include "bind_cut.h"

#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "cuv/corner_cut.h"
#include "cuv/edge_table.h"
#include "cuv/errors.h"

namespace cuv_py {
namespace {

namespace py = pybind11;

// A (rows, cols) integer array of indices into n vertices; refuses other
// dtypes and out-of-range values, naming the row.
template <typename Matrix>
Matrix vertex_indices(const py::object& obj, int cols, long n, const char* name) {
  py::array raw = py::array::ensure(obj);
  if (!raw) throw cuv::InputError(std::string(name) + " must be an integer array");
  if (raw.size() == 0) return Matrix(0, cols);
  if ((raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u') || raw.ndim() != 2 || raw.shape(1) != cols)
    throw cuv::InputError(std::string(name) + " must be an integer array of shape (n, " +
                          std::to_string(cols) + ")");
  const auto arr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
  Matrix M(arr.shape(0), cols);
  const int64_t* data = arr.data();
  for (py::ssize_t r = 0; r < arr.shape(0); ++r)
    for (int c = 0; c < cols; ++c) {
      const int64_t v = data[r * cols + c];
      if (v < 0 || v >= n)
        throw cuv::InputError(std::string(name) + " row " + std::to_string(r) + " has index " +
                              std::to_string(v) + ", not one of the " + std::to_string(n) + " vertices");
      M(r, c) = static_cast<int>(v);
    }
  return M;
}

template <typename T>
py::array_t<T> to_array(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_cut(py::module_& m) {
  m.def(
      "cut_corners",
      [](const py::object& triangles, long n_vertices, const py::object& seams) {
        if (n_vertices < 0 || n_vertices > (1L << 31) - 1)
          throw cuv::InputError("n_vertices must be between 0 and 2^31 - 1");
        const cuv::MatX3i F = vertex_indices<cuv::MatX3i>(triangles, 3, n_vertices, "triangles");
        const cuv::MatX2i S = vertex_indices<cuv::MatX2i>(seams, 2, n_vertices, "seams");
        cuv::CornerCut cut;
        {
          py::gil_scoped_release release;
          cut = cuv::cut_corners(F, cuv::seam_keys(S));
        }
        py::dict out;
        out["copy_of_corner"] = to_array(cut.copy_of_corner);
        out["island_of_triangle"] = to_array(cut.island_of_triangle);
        out["side_order"] = to_array(cut.side_order);
        py::array_t<bool> joined(static_cast<py::ssize_t>(cut.joined_side.size()));
        std::copy(cut.joined_side.begin(), cut.joined_side.end(), joined.mutable_data());
        out["joined_side"] = joined;
        return out;
      },
      py::arg("triangles"), py::arg("n_vertices"), py::arg("seams"),
      "The add-on's cut of triangles (m,3) into UV vertices along seams (k,2) vertex pairs.\n\n"
      "Returns a dict of int64 arrays: 'copy_of_corner' (3m; copies numbered by their\n"
      "smallest corner 3 t + k), 'island_of_triangle' (m; by smallest triangle), 'side_order'\n"
      "(3m; sides 3 t + k by edge, then by side) and the bool array 'joined_side' (3m).\n"
      "Consecutive sides of an edge are joined unless it is a seam. Raises InputError\n"
      "(ValueError) for indices outside [0, n_vertices).");
}

}  // namespace cuv_py
