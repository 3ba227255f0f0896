#pragma once
// The stage after re-weighting (solve_island.cpp): the local repair of the
// faces left flipped, else the whole island untangled or refined
// (refine.h), and what it reports.

#include <string>
#include <vector>

#include "cuv/face_system.h"
#include "cuv/homology.h"
#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"
#include "cuv/options.h"
#include "cuv/types.h"

namespace cuv {

// What produced an island's UVs, for the report.
struct StageReport {
  // "reweighting", "local untangle" (the flipped faces' neighbourhood
  // untangled and refined: local_repair.h), "local untangle+refinement" (then
  // SLIM over the island, with minimize_distortion), "refinement" (SLIM from
  // the flip-free re-weighted map or from a Tutte map), "untangle+refinement"
  // (the whole island untangled with the rows hard, then SLIM), "untangle"
  // (untangled; the refinement did not improve it) or "untangle, flipped
  // faces left" (no attempt came out flip-free: the untangled map with the
  // fewest flipped faces, fewer than re-weighting left)
  std::string stage = "reweighting";
  int refine_iterations = 0;  // Newton steps of the untangling plus SLIM iterations, every attempt
  double energy_before = 0, energy_after = 0;  // symmetric Dirichlet / area (4 = isometric)
};

// The stage after re-weighting: where faces are still flipped (or always,
// with options.minimize_distortion), make the island flip-free and refine
// it, and take the result if it is flip-free with every constraint row
// holding. Flipped faces are first repaired where they are (local_repair.h);
// failing that, the whole island starts over from the re-weighted map
// untangled with the rows hard (untangle.h), failing that from a Tutte map
// projected onto the rows and untangled, each for its whole budget of
// options.untangle_iterations; without rows, from a Tutte map. uv and
// flipped are replaced on success, or by the untangled map with the fewest
// flipped faces (its rows holding) if it has fewer than they do. `scope`
// may limit the attempts to the local repair alone: on its failure uv and
// flipped are left as they came, and the report counts its iterations.
// `faces`: the island's face_geometry if made already (else made here).
enum class RepairScope { local_then_whole_island, local };
StageReport refine_stage(const TriMesh& mesh, const LocalFrames& frames, const Topology& topology,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         const Options& options, MatX2d& uv, std::vector<int>& flipped,
                         RepairScope scope = RepairScope::local_then_whole_island,
                         const std::vector<FaceGeometry>* faces = nullptr);

}  // namespace cuv
