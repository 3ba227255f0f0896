#pragma once
// Per-face frames from the step-1 rotations: theta_f is the rotation that
// takes face f's local frame into the UV plane, propagated over a spanning
// tree of the dual graph by theta_g = theta_f + unfolding + w.

#include <vector>

#include "cuv/local_frames.h"

namespace cuv {

std::vector<double> propagate_frames(const TriMesh& mesh, const LocalFrames& frames,
                                     const std::vector<double>& edge_rotation);

// Largest disagreement (radians, mod 2 pi) over every interior edge between
// theta_g and theta_f + unfolding + w. Zero up to round-off exactly when the
// step-1 rows hold around every vertex and hole.
double max_transport_mismatch(const TriMesh& mesh, const LocalFrames& frames,
                              const std::vector<double>& edge_rotation,
                              const std::vector<double>& theta);

}  // namespace cuv
