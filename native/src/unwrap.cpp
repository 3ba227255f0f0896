#include "cuv/unwrap.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <thread>

#include "cuv/cancel.h"
#include "cuv/constraint_residuals.h"
#include "cuv/island_cache.h"
#include "cuv/islands.h"
#include "cuv/linalg/checks.h"
#include "cuv/lower_constraints.h"
#include "cuv/parallel.h"
#include "cuv/solve_island.h"
#include "cuv/timer.h"
#include "cuv/validate.h"

namespace cuv {
namespace {

// Places the islands side by side along u so they do not overlap, the
// smallest first: an island 1e-12 across placed after one 1e12 across would
// lose every digit to the offset. Each gap is 2% of the larger neighbour.
// Islands held by pins stay where the pins put them; the row starts beyond.
void lay_out_in_a_row(std::vector<IslandSolution>& solutions) {
  std::vector<size_t> order;
  double cursor = 0, previous = 0;
  bool any_placed = false;
  for (size_t i = 0; i < solutions.size(); ++i) {
    if (solutions[i].placed) {
      cursor = std::max(cursor, solutions[i].uv.col(0).maxCoeff());
      previous = std::max(previous, (solutions[i].uv.colwise().maxCoeff() - solutions[i].uv.colwise().minCoeff()).maxCoeff());
      any_placed = true;
    } else {
      order.push_back(i);
    }
  }
  auto extent = [&](size_t i) {
    return (solutions[i].uv.colwise().maxCoeff() - solutions[i].uv.colwise().minCoeff()).maxCoeff();
  };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return extent(a) < extent(b); });
  for (size_t k = 0; k < order.size(); ++k) {
    IslandSolution& s = solutions[order[k]];
    const double size = extent(order[k]);
    if (k > 0 || any_placed) cursor += 0.02 * std::max(previous, size);
    const Eigen::RowVector2d lo = s.uv.colwise().minCoeff();
    const double width = s.uv.col(0).maxCoeff() - lo.x();
    s.uv.rowwise() -= lo - Eigen::RowVector2d(cursor, 0);
    cursor += width;
    previous = size;
  }
}

// A lower bound on what the solve holds besides the factorisations, per
// triangle: the input, the islands' OpenMesh copies with their frames and
// properties, the step 1 and step 2 matrices and the result (measured with
// the CLI on bumpy grids of 180k and 720k triangles: peak RSS minus the step
// 2 factor, about 0.7 kB per triangle).
constexpr double kSetupBytesPerTriangle = 500;

// parallel_for, but a cancelled solve throws Cancelled whatever else failed.
void parallel_for_cancellable(const std::vector<int>& order, const Options& options,
                              const std::function<void(int)>& job, std::atomic<int>* idle = nullptr) {
  try {
    parallel_for(
        order, options.threads,
        [&](int i) {
          throw_if_cancelled(options);
          job(i);
        },
        idle);
  } catch (...) {
    throw_if_cancelled(options);
    throw;
  }
}

}  // namespace

Result unwrap(const MeshInput& input, const Options& options) {
  const SerialOpenMp serial_openmp;
  Result result;
  StageTimer timer(result.timings);
  throw_if_cancelled(options);
  std::optional<EdgeTable> edges = validate_input(input);  // the seam cutting reuses it
  const double setup_bytes = kSetupBytesPerTriangle * double(input.triangles.rows());
  {
    const int faces = static_cast<int>(input.triangles.rows());
    check_memory_limit(options, setup_bytes,
                       "the mesh (" + std::to_string(faces) + " faces)", "its set-up",
                       "unwrap fewer faces at once");
  }
  timer.lap("validate");
  std::vector<Island> islands = partition_along_seams(input, *edges);
  edges.reset();  // about 100 bytes per face
  const int n = static_cast<int>(islands.size());
  const std::vector<int> order =
      largest_first(n, [&](int i) { return islands[i].triangles.size(); });
  std::vector<PreparedIsland> prepared(n);
  if (options.control) {
    options.control->islands_total = n;
    options.control->islands_done = 0;
  }
  // One island at a time may use every thread (as its solve below does).
  const int threads = thread_count(n, options.threads);
  const int island_threads = threads > 1 ? 1 : threads_available(options.threads);
  parallel_for_cancellable(order, options, [&](int i) {
    prepared[i] = build_and_prepare_island(islands[i], input.vertices, island_threads);
  });
  timer.lap("islands");
  const std::vector<IslandConstraints> lowered = lower_constraints(input, islands, prepared);
  timer.lap("constraints");
  throw_if_cancelled(options);

  std::vector<IslandSolution> solutions(n);
  const auto solve_start = std::chrono::steady_clock::now();
  {
    // One island at a time still factorises two matrices at once where it
    // can (step 2 beside step 1, repair clusters): half the threads each.
    const BlasThreads blas(threads > 1 ? 1 : std::max(1, threads_available(options.threads) / 2));
    std::atomic<bool> failed{false};
    std::atomic<int> idle{0};  // workers without an island left, for the last ones' stages
    parallel_for_cancellable(order, options, [&](int i) {
      // Each factorisation's memory check counts the set-up's on top.
      // With one island at a time, its own stages (the local repair) may use the threads.
      IslandContext context{&options, describe_island(islands[i]), setup_bytes,
                            threads > 1 ? 1 : threads_available(options.threads)};
      context.map_unwanted = &failed;
      context.idle_threads = &idle;
      const IslandScope scope(context);
      std::string key;
      if (options.cache) {
        key = island_key(islands[i], input.vertices, lowered[i], options);
        if (options.cache->find(key, solutions[i])) {
          solutions[i].profile["islands_reused"] = 1;
          if (options.control) ++options.control->islands_done;
          return;
        }
      }
      try {
        solutions[i] = solve_island(islands[i], prepared[i], lowered[i], options);
      } catch (const InputError&) {
        failed = true;  // the others then only look for their own faults
        throw;
      }
      if (options.cache && !failed) options.cache->keep(std::move(key), solutions[i]);
      if (options.control) ++options.control->islands_done;
    }, &idle);
    throw_if_cancelled(options);
  }
  result.profile["island_threads"] = threads;
  result.profile["islands_solve_wall"] =
      seconds_since(solve_start);
  timer.skip();  // the islands' own stage timings are added below
  lay_out_in_a_row(solutions);

  const int m = static_cast<int>(input.triangles.rows());
  result.uv.resize(3 * m, 2);
  result.island_of_face.assign(m, -1);
  DistortionSums distortion;
  std::vector<MatX2d> island_uv(n);
  for (int i = 0; i < n; ++i) {
    const Island& island = islands[i];
    IslandSolution& s = solutions[i];
    for (size_t k = 0; k < island.triangles.size(); ++k) {
      const int t = island.triangles[k];
      result.island_of_face[t] = i;
      for (int c = 0; c < 3; ++c) result.uv.row(3 * t + c) = s.uv.row(island.corner_vertex[k][c]);
    }
    for (int f : s.flipped) result.flipped_faces.push_back(island.triangles[f]);
    result.islands.push_back({static_cast<int>(island.triangles.size()),
                              static_cast<int>(prepared[i].topology.loops.size()), s.iterations,
                              static_cast<int>(s.flipped.size()), s.stage.stage,
                              s.stage.refine_iterations, s.stage.energy_before, s.stage.energy_after});
    result.iterations = std::max(result.iterations, s.iterations);
    distortion.add(s.distortion);
    for (const auto& [stage, seconds] : s.timings) result.timings[stage] += seconds;
    for (const auto& [key, value] : s.profile)
      result.profile[key] = key == "step2_factor_nonzeros" ? std::max(result.profile[key], value)
                                                           : result.profile[key] + value;
    if (result.step2_iterations.size() < s.step2_iterations.size())
      result.step2_iterations.resize(s.step2_iterations.size(), 0.0);
    for (size_t k = 0; k < s.step2_iterations.size(); ++k)
      result.step2_iterations[k] += s.step2_iterations[k];
    island_uv[i] = std::move(s.uv);
  }
  std::sort(result.flipped_faces.begin(), result.flipped_faces.end());
  result.distortion = distortion.mean();
  check_finite(result.uv, "the UV result");
  if (!input.constraints.empty())  // nothing to measure (and no edge index to build)
    result.constraints = measure_constraints(input, islands, island_uv);
  timer.lap("assemble");
  return result;
}

}  // namespace cuv
