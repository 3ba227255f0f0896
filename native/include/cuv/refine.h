#pragma once
// Flip-free refinement (issue 7): from a flip-free start, minimise the
// symmetric Dirichlet energy sum_t A_t (|J_t|^2 + |J_t^-1|^2) by SLIM's
// reweighted proxy (Rabinovich et al. 2017) with the step-2 constraint rows
// hard (every proxy solve satisfies C x = d, so once a full step is taken
// the constraints hold exactly), and a line search that never lets a
// triangle reach zero area. The infinite barrier at zero area keeps it so.

#include <memory>
#include <vector>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/types.h"

namespace cuv {

struct StepSetup;  // step_setup.h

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
// local_repair.h); `setup`: the untangling's on the same faces and rows
// (UntangleSchedule::setup), whose systems and solver's analysis the
// steps then share.
RefineResult refine_flip_free(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations, double tolerance = 1e-6,
                              std::shared_ptr<StepSetup> setup = nullptr);

// Mean symmetric Dirichlet energy of the faces (area weighted; 4 =
// isometric), infinite if any is flipped.
double symmetric_dirichlet(const std::vector<FaceGeometry>& faces, const MatX2d& uv);

// The similarity of uv (rotation, scale, translation; scales at 1) that
// brings it closest to the rows: a flip-free map stays flip-free, and the
// refinement has less far to go.
MatX2d fit_to_rows(const EdgeRows& rows, const MatX2d& uv);

}  // namespace cuv
