#include "bind_cut.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "cuv/corner_cut.h"
#include "cuv/edge_chains.h"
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

// Flags (0 / 1 bytes) as a bool array.
template <typename Byte>
py::array_t<bool> to_bool_array(const std::vector<Byte>& flags) {
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
  std::copy(flags.begin(), flags.end(), out.mutable_data());
  return out;
}

// A 1-D integer array as int64 values (`what` names it in the error).
std::vector<int64_t> integers(const py::object& obj, const char* what) {
  py::array raw = py::array::ensure(obj);
  if (!raw || raw.ndim() != 1 || (raw.size() > 0 && raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u'))
    throw cuv::InputError(std::string(what) + " must be a 1-D integer array");
  const auto arr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
  return std::vector<int64_t>(arr.data(), arr.data() + arr.size());
}

}  // namespace

void bind_cut(py::module_& m) {
  m.def(
      "split_chains",
      [](const py::object& pairs_obj, const py::object& kinds_obj, const py::object& bounds_obj) {
        py::array raw = py::array::ensure(pairs_obj);
        if (!raw || (raw.size() > 0 && ((raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u') ||
                                        raw.ndim() != 2 || raw.shape(1) != 2)))
          throw cuv::InputError("pairs must be an integer array of shape (k, 2)");
        const auto arr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
        std::vector<std::array<int64_t, 2>> pairs(static_cast<size_t>(raw.size() / 2));
        for (size_t i = 0; i < pairs.size(); ++i) pairs[i] = {arr.data()[2 * i], arr.data()[2 * i + 1]};
        const std::vector<int64_t> kinds = kinds_obj.is_none() ? std::vector<int64_t>() : integers(kinds_obj, "kinds");
        std::vector<int64_t> bounds = bounds_obj.is_none() ? std::vector<int64_t>{0, static_cast<int64_t>(pairs.size())}
                                                           : integers(bounds_obj, "bounds");
        if (!kinds.empty() && kinds.size() != pairs.size())
          throw cuv::InputError("kinds must have one class per pair");
        if (bounds.empty() || bounds.front() != 0 || bounds.back() != static_cast<int64_t>(pairs.size()) ||
            !std::is_sorted(bounds.begin(), bounds.end()))
          throw cuv::InputError("bounds must rise from 0 to the number of pairs");
        cuv::EdgeChains chains;
        {
          py::gil_scoped_release release;
          chains = cuv::split_chains(pairs, kinds, bounds);
        }
        py::dict out;
        out["nodes"] = to_array(chains.nodes);
        out["node_start"] = to_array(chains.node_start);
        out["edges"] = to_array(chains.edges);
        out["edge_start"] = to_array(chains.edge_start);
        out["closed"] = to_bool_array(chains.closed);
        out["kind"] = to_array(chains.kind);
        out["group_start"] = to_array(chains.group_start);
        return out;
      },
      py::arg("pairs"), py::arg("kinds") = py::none(), py::arg("bounds") = py::none(),
      "The maximal chains of the graph of edges pairs (k, 2): they end at vertices of degree\n"
      "other than 2 and where the class kinds (k,) changes; what is left are loops. Each group\n"
      "of edges [bounds[g], bounds[g + 1]) is split on its own. Returns a dict of arrays:\n"
      "chain c's 'nodes' [node_start[c], node_start[c + 1]) and edge ids 'edges' [edge_start[c],\n"
      "edge_start[c + 1]), 'closed', 'kind' per chain, and group g's chains [group_start[g],\n"
      "group_start[g + 1]). The order is cut.split_chains' in the add-on.");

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
        out["joined_side"] = to_bool_array(cut.joined_side);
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
