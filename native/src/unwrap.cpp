#include "cuv/unwrap.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "cuv/islands.h"
#include "cuv/linalg/checks.h"
#include "cuv/solve_island.h"
#include "cuv/timer.h"
#include "cuv/validate.h"

namespace cuv {
namespace {

// Solves every island, in parallel; rethrows the error of the lowest
// failing island so the message does not depend on thread timing.
std::vector<IslandSolution> solve_all(std::vector<Island>& islands, const Options& options) {
  const int n = static_cast<int>(islands.size());
  std::vector<IslandSolution> solutions(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        solutions[i] = solve_island(islands[i], options);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(n, options.threads > 0 ? options.threads : hardware);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return solutions;
}

// Places the islands side by side along u, so they do not overlap.
void lay_out_in_a_row(std::vector<IslandSolution>& solutions) {
  double largest = 0;
  for (const auto& s : solutions) {
    const Eigen::Vector2d extent = s.uv.colwise().maxCoeff() - s.uv.colwise().minCoeff();
    largest = std::max(largest, extent.maxCoeff());
  }
  const double margin = 0.02 * largest;
  double cursor = 0;
  for (auto& s : solutions) {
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
  timer.lap("islands");

  std::vector<IslandSolution> solutions = solve_all(islands, options);
  timer.skip();  // the islands' own stage timings are added below
  lay_out_in_a_row(solutions);

  const int m = static_cast<int>(input.triangles.rows());
  result.uv.resize(3 * m, 2);
  result.island_of_face.assign(m, -1);
  DistortionSums distortion;
  for (size_t i = 0; i < islands.size(); ++i) {
    const Island& island = islands[i];
    IslandSolution& s = solutions[i];
    for (size_t k = 0; k < island.triangles.size(); ++k) {
      const int t = island.triangles[k];
      result.island_of_face[t] = static_cast<int>(i);
      for (int c = 0; c < 3; ++c) result.uv.row(3 * t + c) = s.uv.row(island.corner_vertex[k][c]);
    }
    for (int f : s.flipped) result.flipped_faces.push_back(island.triangles[f]);
    result.islands.push_back({static_cast<int>(island.triangles.size()), s.boundary_loops,
                              s.iterations, static_cast<int>(s.flipped.size())});
    result.iterations = std::max(result.iterations, s.iterations);
    distortion.add(s.distortion);
    for (const auto& [stage, seconds] : s.timings) result.timings[stage] += seconds;
  }
  std::sort(result.flipped_faces.begin(), result.flipped_faces.end());
  result.distortion = distortion.mean();
  check_finite(result.uv, "the UV result");
  timer.lap("assemble");
  return result;
}

}  // namespace cuv
