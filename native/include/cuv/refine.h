#pragma once
// Flip-free refinement (issue 7): from a flip-free start, minimise the
// symmetric Dirichlet energy sum_t A_t (|J_t|^2 + |J_t^-1|^2) by SLIM's
// reweighted proxy (Rabinovich et al. 2017) with the step-2 constraint rows
// hard (every proxy solve satisfies C x = d, so once a full step is taken
// the constraints hold exactly), and a line search that never lets a
// triangle reach zero area. The infinite barrier at zero area keeps it so.

#include "cuv/edge_rows.h"
#include "cuv/types.h"

namespace cuv {

struct RefineResult {
  MatX2d uv;                  // per island vertex
  bool success = false;       // flip-free and every constraint row holds
  int iterations = 0;
  double energy_start = 0, energy_end = 0;  // symmetric Dirichlet / area (4 = isometric)
  double violation = 0;       // max |C x - d|
};

RefineResult refine_flip_free(const TriMesh& mesh, const LocalFrames& frames, const EdgeRows& rows,
                              const MatX2d& start, int max_iterations);

// Mean symmetric Dirichlet energy (area weighted); infinite if any face is flipped.
double symmetric_dirichlet(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv);

}  // namespace cuv
