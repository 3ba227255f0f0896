#pragma once
// What every harness checks after a call into the library: only the two
// documented exceptions may leave it, and a result holds no NaN.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cuv/errors.h"
#include "cuv/unwrap.h"

namespace cuv_fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();  // libFuzzer saves the input as crash-*
}

// Runs `call`, which returns a cuv::Result; checks the result.
template <typename F>
void expect_result_or_error(const cuv::MeshInput* input, F&& call) {
  try {
    const cuv::Result r = call();
    if (!r.uv.allFinite()) finding("a non-finite UV in a successful result");
    if (input && r.uv.rows() != 3 * input->triangles.rows()) finding("the result has the wrong number of UVs");
    if (input && r.island_of_face.size() != static_cast<size_t>(input->triangles.rows()))
      finding("island_of_face has the wrong size");
    for (int f : r.flipped_faces)
      if (f < 0 || (input && f >= input->triangles.rows())) finding("a flipped face index out of range");
    if (!(r.distortion.conformal == r.distortion.conformal) || !(r.distortion.isometric == r.distortion.isometric))
      finding("NaN distortion");
    for (const auto& c : r.constraints)
      if (!(c.residual == c.residual)) finding("NaN constraint residual");
  } catch (const cuv::InputError& e) {
    if (std::string(e.what()).empty()) finding("an InputError without a message");
  } catch (const cuv::SolverError& e) {
    // A clear error, not a crash; CUV_FUZZ_STRICT=1 makes it a finding to study.
    if (std::getenv("CUV_FUZZ_STRICT")) finding(std::string("SolverError: ") + e.what());
  } catch (const std::exception& e) {
    finding(std::string("an undocumented exception: ") + e.what());
  } catch (...) {
    finding("an exception of unknown type");
  }
}

}  // namespace cuv_fuzz
