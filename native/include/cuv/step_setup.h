#pragma once
// What the untangling and the refinement of one list of faces under one
// set of rows build before their first step: the rows' projector (a
// factorisation of C C^T), the faces' matrix with its pattern, its block
// over the free unknowns, and the steps' solver. A repair patch
// (local_repair.cpp) is untangled, perhaps stopped and resumed, then
// refined, all on one of these (UntangleSchedule::setup, then
// refine_flip_free's), where each run had built all but the solver anew:
// tests/bench/ab.py (80 cases, 3 rounds), the maps the same bit for bit,
// the repairs 0.957 of the time (constrained man 0.92, lion-head 0.93),
// the solves 0.993.

#include <memory>
#include <vector>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/linalg/lagged_cholesky.h"
#include "cuv/row_projector.h"
#include "cuv/step_system.h"

namespace cuv {

struct StepSetup {
  // `faces` and `rows` must outlive it (the projector refers to the rows).
  StepSetup(const std::vector<FaceGeometry>& faces, int n, const EdgeRows& rows)
      : projector(rows), system(faces, n, rows), step(rows, system.matrix()), faces_(&faces), rows_(&rows) {}

  // Made for these very faces and rows (the same objects): a run on others
  // makes its own.
  bool serves(const std::vector<FaceGeometry>& faces, const EdgeRows& rows) const {
    return &faces == faces_ && &rows == rows_;
  }

  RowProjector projector;
  FaceSystem system;  // refilled by every step
  StepSystem step;
  std::shared_ptr<LaggedCholesky> solver;  // null until a run makes one (for `step`)

 private:
  const std::vector<FaceGeometry>* faces_;
  const EdgeRows* rows_;
};

// `setup` if it serves these faces and rows, else a new one made for them.
inline std::shared_ptr<StepSetup> setup_for(std::shared_ptr<StepSetup> setup, const std::vector<FaceGeometry>& faces,
                                            int n, const EdgeRows& rows) {
  if (setup && setup->serves(faces, rows)) return setup;
  return std::make_shared<StepSetup>(faces, n, rows);
}

}  // namespace cuv
