#include "cuv/unwrap.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <thread>

#include "cuv/constraint_residuals.h"
#include "cuv/islands.h"
#include "cuv/linalg/checks.h"
#include "cuv/lower_constraints.h"
#include "cuv/solve_island.h"
#include "cuv/timer.h"
#include "cuv/validate.h"

namespace cuv {
namespace {

// Runs job(i) for i in [0, n) on a few threads; rethrows the error of the
// lowest failing i so the message does not depend on thread timing.
void parallel_for(int n, int threads_wanted, const std::function<void(int)>& job) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(n, threads_wanted > 0 ? threads_wanted : hardware);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// Places the islands side by side along u so they do not overlap; islands
// held by pins stay where the pins put them.
void lay_out_in_a_row(std::vector<IslandSolution>& solutions) {
  double largest = 0, cursor = 0;
  for (const auto& s : solutions) {
    const Eigen::Vector2d extent = s.uv.colwise().maxCoeff() - s.uv.colwise().minCoeff();
    largest = std::max(largest, extent.maxCoeff());
    if (s.placed) cursor = std::max(cursor, s.uv.col(0).maxCoeff());
  }
  const double margin = 0.02 * largest;
  if (cursor > 0) cursor += margin;
  for (auto& s : solutions) {
    if (s.placed) continue;
    const Eigen::RowVector2d lo = s.uv.colwise().minCoeff();
    const double width = s.uv.col(0).maxCoeff() - lo.x();
    s.uv.rowwise() -= lo - Eigen::RowVector2d(cursor, 0);
    cursor += width + margin;
  }
}

}  // namespace

Result unwrap(const MeshInput& input, const Options& options) {
  Result result;
  StageTimer timer(result.timings);
  validate_input(input);
  timer.lap("validate");
  std::vector<Island> islands = cut_along_seams(input);
  const int n = static_cast<int>(islands.size());
  std::vector<PreparedIsland> prepared(n);
  parallel_for(n, options.threads, [&](int i) { prepared[i] = prepare_island(islands[i]); });
  timer.lap("islands");
  const std::vector<IslandConstraints> lowered = lower_constraints(input, islands, prepared);
  timer.lap("constraints");

  std::vector<IslandSolution> solutions(n);
  parallel_for(n, options.threads, [&](int i) {
    solutions[i] = solve_island(islands[i], prepared[i], lowered[i], options);
  });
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
                              static_cast<int>(s.flipped.size())});
    result.iterations = std::max(result.iterations, s.iterations);
    distortion.add(s.distortion);
    for (const auto& [stage, seconds] : s.timings) result.timings[stage] += seconds;
    island_uv[i] = std::move(s.uv);
  }
  std::sort(result.flipped_faces.begin(), result.flipped_faces.end());
  result.distortion = distortion.mean();
  check_finite(result.uv, "the UV result");
  result.constraints = measure_constraints(input, islands, island_uv);
  timer.lap("assemble");
  return result;
}

}  // namespace cuv
