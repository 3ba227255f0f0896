#include "island_steps.h"

#include "cuv/frames.h"
#include "cuv/rotations.h"

namespace cuv_test {

SteppedIsland step1(const cuv::MeshInput& in) {
  SteppedIsland p;
  p.islands = cuv::cut_along_seams(in);
  for (auto& island : p.islands) p.prepared.push_back(cuv::prepare_island(island));
  p.lowered = cuv::lower_constraints(in, p.islands, p.prepared);
  const cuv::TriMesh& mesh = p.islands[0].mesh;
  const auto& frames = p.prepared[0].frames;
  const auto w = cuv::solve_rotations(
      cuv::build_rotation_system(mesh, frames, p.prepared[0].topology, &p.lowered[0]), "test");
  p.theta = cuv::propagate_frames(mesh, frames, w);
  return p;
}

}  // namespace cuv_test
