#include "cuv/solve_island.h"

#include "cuv/errors.h"
#include "cuv/frames.h"
#include "cuv/homology.h"
#include "cuv/injectivity.h"
#include "cuv/rotations.h"
#include "cuv/stitch.h"
#include "cuv/timer.h"

namespace cuv {
namespace {

// Moves the island to its centroid and scales it to a unit bounding-box
// diagonal; returns the scale to multiply the UVs by.
double normalise(TriMesh& mesh) {
  OpenMesh::Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300), centre(0, 0, 0);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    lo.minimize(p);
    hi.maximize(p);
  }
  centre = (lo + hi) / 2;
  const double diagonal = (hi - lo).norm();
  for (auto v : mesh.vertices()) mesh.set_point(v, (mesh.point(v) - centre) / diagonal);
  return diagonal;
}

}  // namespace

IslandSolution solve_island(Island& island, const Options& options) {
  IslandSolution out;
  StageTimer timer(out.timings);
  TriMesh& mesh = island.mesh;
  const Topology topology = analyse_topology(island);
  out.boundary_loops = static_cast<int>(topology.loops.size());
  const double scale = normalise(mesh);
  const LocalFrames frames = compute_local_frames(mesh);
  timer.lap("islands");

  const std::string where = describe_island(island);
  const RotationSystem system = build_rotation_system(mesh, frames, topology);
  const std::vector<double> w = solve_rotations(system, where);
  const std::vector<double> theta = propagate_frames(mesh, frames, w);
  // Holds by construction when step 1 is right; a cheap guard against garbage.
  const double mismatch = max_transport_mismatch(mesh, frames, w, theta);
  if (!(mismatch < 1e-6)) {
    throw SolverError("step 1 of " + where + ": frames do not close up (mismatch " +
                      std::to_string(mismatch) + " rad)");
  }
  timer.lap("step1");

  Stitcher stitcher(mesh, frames, theta);
  InjectivityOutcome stitched = stitch_without_flips(stitcher, mesh, options);
  timer.lap("step2");

  out.distortion = distortion_sums(mesh, frames, stitched.uv);
  out.uv = stitched.uv * scale;
  out.iterations = stitched.iterations;
  out.flipped = std::move(stitched.flipped);
  timer.lap("metrics");
  return out;
}

}  // namespace cuv
