#pragma once
// What several test files need besides meshes: a scratch folder per test,
// text files in and out, the `cuv` executable run with its output captured,
// the message of an InputError, and a sparse positive definite matrix.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cuv/errors.h"
#include "cuv/unwrap.h"

namespace cuv_test {

// CUV_TEST_TMPDIR/group/Suite.Test/name; the folder is created. One folder
// per test, because ctest runs the tests in parallel processes.
std::string scratch_path(const std::string& group, const std::string& name);

std::string read_text(const std::string& path);
void write_text_file(const std::string& path, const std::string& text);

struct CommandRun {
  int status = -1;  // exit status, -1 if the process did not exit normally
  std::string out, err;
};

// Runs `cuv ARGS` (ARGS quoted by the caller) with stdout and stderr
// captured in files of the current test's scratch folder.
CommandRun run_cuv(const std::string& args, const std::string& group);

// The message of the `Error` that `f` throws, or "" if it throws none.
template <typename Error, typename F>
std::string thrown_message(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The message of the InputError `f` throws, or "" if it throws none.
template <typename F>
std::string input_error(F&& f) {
  return thrown_message<cuv::InputError>(std::forward<F>(f));
}

// An OBJ as the CLI writes it: positions, texture coordinates and faces
// of (vertex, vt) pairs, 0-based. A corner without a vt gets -1.
struct ObjFile {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector2d> vt;
  std::vector<std::vector<std::pair<int, int>>> faces;
};
ObjFile read_obj(const std::string& path);

// The InputError of unwrapping `in` with default options, or "".
std::string unwrap_error(const cuv::MeshInput& in);

// A g x g grid's Laplacian with uneven springs plus a small diagonal, g x g
// unknowns numbered row by row: positive definite. The lower triangle, or
// both with `upper_too`.
Eigen::SparseMatrix<double> grid_laplacian(int g, bool upper_too = false);

}  // namespace cuv_test
