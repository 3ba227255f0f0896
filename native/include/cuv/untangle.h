#pragma once
// Untangling with the constraints hard (issue 7): from a map that satisfies
// the step-2 rows C x = d but has inverted triangles (the re-weighted map),
// or from any map (projected onto C x = d first), minimise the smooth
// untangling energy of Garanzha et al. 2021 ("Foldover-free maps in 50
// lines of code"): per face, area weighted,
//   f_eps(J) = ((1 - th) |J|_F^2 + th (1 + det^2)) / chi(det, eps),
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,  th = 1/2 (the paper's 1/128
// is for a fixed boundary; with a free one the map shrinks),
// finite for inverted faces, with eps lowered by the paper's rule until no
// face is inverted (or the count of inverted faces stops improving). The
// scales get a barrier w (alpha + 1/alpha) so no constrained edge turns
// back. Each step is a projected Newton step (per-face Hessian made positive
// semi-definite) restricted to C dx = 0 (augmented Lagrangian
// on CHOLMOD, then an exact projection with C C^T), so the rows stay exact;
// the scale multipliers alpha stay positive (the step is capped). The
// unknowns a row holds alone (pins) stay out of the factorised system, and
// a large system is mostly solved by CG on an earlier step's factorisation
// (lagged_cholesky.h).

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/linalg/lagged_cholesky.h"
#include "cuv/local_frames.h"
#include "cuv/row_projector.h"
#include "cuv/types.h"

namespace cuv {

struct StepSetup;  // step_setup.h

struct UntangleResult {
  MatX2d uv;
  Eigen::VectorXd alpha;
  bool success = false;  // no face with area <= 0, every row holds, every alpha > 0
  int iterations = 0;
  int flipped_start = 0;  // inverted faces (short of min_det) at the (projected) start
  int flipped_best = 0;   // the fewest at any iteration
  double violation = 0;   // max |C x - d|
};

// Stopping and resuming an untangling (local_repair.cpp finishes the last
// few short faces on a smaller patch, then goes on where it stopped).
struct UntangleSchedule {
  double eps = 0;      // in: eps to start from (0: the paper's start); out: eps to go on with
  int patience = 40;   // iterations without a new fewest count of short faces before giving up
  int stuck_patience = 1 << 30;  // the same while no face has come right since the start
  int right_patience = 1 << 30;  // the same once one has
  int stop_at = 0;     // stop once a full Newton step leaves 1..stop_at faces short (0: never),
  int stop_share = 0;  // or up to 1/stop_share of those short at the start, if more
  bool stopped = false;          // out: it stopped there
  std::vector<int> short_faces;  // out, when stopped: the faces short of min_det
  // in/out: what the run built before its first step, the Newton steps'
  // solver and its factor (lagged_cholesky.h) among it (step_setup.h): a
  // run resumed on the same faces and rows takes the steps the run would
  // have taken without the stop, and builds nothing (on others, it makes
  // a setup of its own)
  std::shared_ptr<StepSetup> setup;
};

UntangleResult untangle(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                        const MatX2d& start, int max_iterations);
// The same on a list of faces over n vertices (a patch of an island:
// local_repair.h); with min_det, done only once each face's Jacobian
// determinant exceeds its entry (instead of 0); with schedule, started,
// stopped and resumed as it says.
UntangleResult untangle(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows,
                        const MatX2d& start, int max_iterations,
                        const std::vector<double>* min_det = nullptr,
                        UntangleSchedule* schedule = nullptr);

}  // namespace cuv
