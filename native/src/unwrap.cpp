#include "cuv/unwrap.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <numeric>
#include <optional>
#include <thread>

#include "cuv/cancel.h"
#include "cuv/constraint_residuals.h"
#include "cuv/islands.h"
#include "cuv/linalg/checks.h"
#include "cuv/lower_constraints.h"
#include "cuv/solve_island.h"
#include "cuv/timer.h"
#include "cuv/validate.h"

namespace cuv {
namespace {

// The number of threads parallel_for uses for n jobs.
int thread_count(int n, int threads_wanted) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(n, threads_wanted > 0 ? threads_wanted : hardware));
}

// Runs job(order[k]) for k in [0, n) on a few threads, taking the jobs in
// that order (largest island first balances the threads); rethrows the error
// of the lowest failing index so the message does not depend on thread timing.
void parallel_for(const std::vector<int>& order, int threads_wanted,
                  const std::function<void(int)>& job) {
  const int n = static_cast<int>(order.size());
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k = next++; k < n; k = next++) {
      try {
        job(order[k]);
      } catch (...) {
        errors[order[k]] = std::current_exception();
      }
    }
  };
  const int threads = thread_count(n, threads_wanted);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// OpenBLAS runs its own threads under CHOLMOD's supernodal factorisation.
// While islands are solved on several threads at once, each island's BLAS
// runs on its own thread instead: two levels of threads on the same cores
// only contend (OpenBLAS's idle threads spin), measured slower on 2 cores.
// Looked up at run time: the reference BLAS has no such calls.
class SingleThreadedBlas {
 public:
  explicit SingleThreadedBlas(bool active) {
    if (!active) return;
    get_ = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    set_ = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (!get_ || !set_) return;
    saved_ = get_();
    set_(1);
  }
  ~SingleThreadedBlas() {
    if (saved_ > 0) set_(saved_);
  }
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  int (*get_)() = nullptr;
  void (*set_)(int) = nullptr;
  int saved_ = 0;
};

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
                              const std::function<void(int)>& job) {
  try {
    parallel_for(order, options.threads, [&](int i) {
      throw_if_cancelled(options);
      job(i);
    });
  } catch (...) {
    throw_if_cancelled(options);
    throw;
  }
}

}  // namespace

Result unwrap(const MeshInput& input, const Options& options) {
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
  std::vector<Island> islands = cut_along_seams(input, *edges);
  edges.reset();  // about 100 bytes per face
  const int n = static_cast<int>(islands.size());
  std::vector<int> largest_first(n);
  std::iota(largest_first.begin(), largest_first.end(), 0);
  std::stable_sort(largest_first.begin(), largest_first.end(), [&](int a, int b) {
    return islands[a].triangles.size() > islands[b].triangles.size();
  });
  std::vector<PreparedIsland> prepared(n);
  if (options.control) {
    options.control->islands_total = n;
    options.control->islands_done = 0;
  }
  parallel_for_cancellable(largest_first, options,
                           [&](int i) { prepared[i] = prepare_island(islands[i]); });
  timer.lap("islands");
  const std::vector<IslandConstraints> lowered = lower_constraints(input, islands, prepared);
  timer.lap("constraints");
  throw_if_cancelled(options);

  std::vector<IslandSolution> solutions(n);
  const int threads = thread_count(n, options.threads);
  const auto solve_start = std::chrono::steady_clock::now();
  {
    SingleThreadedBlas blas(threads > 1);
    parallel_for_cancellable(largest_first, options, [&](int i) {
      // Each factorisation's memory check counts the set-up's on top.
      const IslandContext context{&options, describe_island(islands[i]), setup_bytes};
      const IslandScope scope(context);
      solutions[i] = solve_island(islands[i], prepared[i], lowered[i], options);
      if (options.control) ++options.control->islands_done;
    });
    throw_if_cancelled(options);
  }
  result.profile["island_threads"] = threads;
  result.profile["islands_solve_wall"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count();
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
