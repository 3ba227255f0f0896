#pragma once
// Step 2's Stitcher for an island, its matrix factorised ahead where that
// applies. Without constraint rows or pins the step-2 matrix does not
// depend on step 1: where the island has a second thread (cancel.h), a
// worker factorises it there while step 1 runs (each on one BLAS thread
// meanwhile, which changes the UVs only by the BLAS's rounding, 5e-12 on
// lion). Solve time, best of 4 interleaved: bear 0.22 -> 0.13 s, diplodocus
// 0.66 -> 0.55 s, armadillo 0.89 -> 0.71 s, bunny00 1.11 -> 1.06 s; a 1M
// grid through the CLI 7.9 -> 6.3 s. Both factors are then held at once
// (1M: peak 0.98 -> 1.22 GB), which each factorisation's memory check does
// not see: under a memory limit, only with room for four times the set-up
// (the whole peak was 2.4 times it at 1M).
// The worker's first job there is AMD's order of the step-2 matrix, the
// island's vertex graph (Stitcher::order_by_vertices), and step 1 orders
// the rows of its normal equations, the same graph less the border, by it
// instead of running AMD itself: the ordering leaves step 1's critical path
// for the worker's slack. CLI, best of 3 interleaved over the 16 real
// meshes without constraints: step 1 0.774 -> 0.671 s, the solve 2.32 ->
// 2.20 s (bunny00 0.347 -> 0.333 s, lion 0.058 -> 0.051 s); over them and
// the 94 cases the same flips, iterations and isometric distortion (to
// 0.1%); the UVs move by the new rounding (bunny00 by 2e-6 of the
// island's size, man 2e-4). The worker builds the Stitcher (its pattern)
// too, while step 1 builds its rows and then, waiting for the order, what
// later stages need of the mesh alone (solve_island).
// With rows (or pins) the matrix depends on step 1, its pattern does not:
// the worker builds the Stitcher and analyses the coupled [u; v; alpha]
// pattern instead, and set_rotations gives it step 1's rows. Where the
// scales' Schur complement serves (stitch.cpp, kSchurUpTo), the worker
// factorises its u-block matrix, which step 1 does not change, at
// re-weighting's first weights (Stitcher::factorize_ahead). Solve time
// with the benchmark's constraint sets, CLI, best of 5 interleaved:
// bunny00 1.02 -> 0.90 s, armadillo 1.99 -> 1.88 s, fandisk_large 0.20 ->
// 0.17 s, diplodocus 1.36 -> 1.31 s; lion 0.28 -> 0.27 s and
// mannequin-devil 0.56 -> 0.53 s with OPENBLAS_NUM_THREADS=1 (without it
// OpenBLAS's idle thread spins for its first 0.1 s or so beside the two,
// and a CLI run that short came out 2% slower; in Blender numpy has long
// loaded OpenBLAS).

#include <exception>
#include <future>
#include <optional>
#include <thread>
#include <vector>

#include "cuv/cancel.h"
#include "cuv/parallel.h"
#include "cuv/stitch.h"

namespace cuv {

class StitchAhead {
 public:
  // Starts the worker when the island qualifies; `context` is the island's
  // scope (cancel polls, memory limit, threads) and must outlive this.
  StitchAhead(const TriMesh& mesh, const LocalFrames& frames, const IslandConstraints& constraints,
              const IslandContext& context);
  ~StitchAhead();  // joins the worker (step 1 may have thrown)
  StitchAhead(const StitchAhead&) = delete;
  StitchAhead& operator=(const StitchAhead&) = delete;

  // The Stitcher with step 1's rotations: the one factorised ahead (the
  // worker joined, its error rethrown) or a new one. moved_pins: as
  // Stitcher::set_rotations.
  Stitcher& with_rotations(const std::vector<double>& theta, const IslandConstraints* moved_pins = nullptr);

  // Where step 2 is factorised ahead, the order its analysis takes, as
  // island vertices (Stitcher::order_by_vertices; the worker's first job,
  // waited for here); else empty. Step 1 orders its vertex rows by it.
  const std::vector<int>& vertex_order();

 private:
  const TriMesh& mesh_;
  const LocalFrames& frames_;
  const IslandConstraints& constraints_;
  std::optional<Stitcher> stitcher_;
  std::optional<BlasThreads> blas_;
  std::exception_ptr error_;
  std::promise<std::vector<int>> order_promise_;
  std::future<std::vector<int>> order_future_;
  std::vector<int> order_;
  std::thread worker_;
  bool ahead_ = false;     // factorised ahead (no rows)
  bool analysed_ = false;  // analysed ahead (rows)
};

}  // namespace cuv
