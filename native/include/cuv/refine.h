#pragma once
// Flip-free refinement (issue 7): from a flip-free start, minimise the
// symmetric Dirichlet energy sum_t A_t (|J_t|^2 + |J_t^-1|^2) by SLIM's
// reweighted proxy (Rabinovich et al. 2017) with the step-2 constraint rows
// hard (every proxy solve satisfies C x = d, so once a full step is taken
// the constraints hold exactly), and a line search that never lets a
// triangle reach zero area. The infinite barrier at zero area keeps it so.

#include <memory>
#include <string>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/homology.h"
#include "cuv/linalg/lagged_cholesky.h"
#include "cuv/options.h"
#include "cuv/types.h"

namespace cuv {

struct RefineResult {
  MatX2d uv;                  // per island vertex
  bool success = false;       // flip-free and every constraint row holds
  int iterations = 0;
  double energy_start = 0, energy_end = 0;  // symmetric Dirichlet / area (4 = isometric)
  double violation = 0;       // max |C x - d|
};

// A start that satisfies the rows (its scales recovered from its UVs) stays
// feasible in every step; any other is first fitted to them by a similarity
// and the steps move it towards them. Stops when an iteration lowers the
// energy by less than `tolerance` (relative) once feasible.
RefineResult refine_flip_free(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations, double tolerance = 1e-6);
// The same on a list of faces over n vertices (a patch of an island:
// local_repair.h); `solver`: the untangling's on the same faces and rows
// (UntangleSchedule::solver), whose analysis the steps then share.
RefineResult refine_flip_free(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations, double tolerance = 1e-6,
                              std::shared_ptr<LaggedCholesky> solver = nullptr);

// What produced an island's UVs, for the report.
struct StageReport {
  // "reweighting", "local untangle" (the flipped faces' neighbourhood
  // untangled and refined: local_repair.h), "local untangle+refinement" (then
  // SLIM over the island, with minimize_distortion), "refinement" (SLIM from
  // the flip-free re-weighted map or from a Tutte map), "untangle+refinement"
  // (the whole island untangled with the rows hard, then SLIM) or "untangle"
  // (untangled; the refinement did not improve it)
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
// projected onto the rows and untangled; without rows, from a Tutte map.
// uv and flipped are replaced only on success. `scope` may limit the
// attempts to the local repair alone: on its failure uv and flipped are
// left as they came, and the report counts its iterations. `faces`: the
// island's face_geometry if made already (else made here).
enum class RepairScope { local_then_whole_island, local };
StageReport refine_stage(const TriMesh& mesh, const LocalFrames& frames, const Topology& topology,
                         const std::vector<double>& theta, const IslandConstraints& constraints,
                         const Options& options, MatX2d& uv, std::vector<int>& flipped,
                         RepairScope scope = RepairScope::local_then_whole_island,
                         const std::vector<FaceGeometry>* faces = nullptr);

// Mean symmetric Dirichlet energy (area weighted); infinite if any face is flipped.
double symmetric_dirichlet(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv);

}  // namespace cuv
