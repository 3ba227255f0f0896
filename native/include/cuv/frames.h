#pragma once
// Per-face frames from the step-1 rotations: theta_f is the rotation that
// takes face f's local frame into the UV plane, propagated over a spanning
// tree of the dual graph by theta_g = theta_f + unfolding + w.

#include <vector>

#include "cuv/local_frames.h"

namespace cuv {

// What the propagation and its check read, laid out once from the mesh
// alone (solve_island builds it while step 1 waits for step 2's vertex
// order): one crossing per interior edge, from one face into the other,
// the spanning tree's first, in breadth-first order from a root per dual
// component (theta 0 there; an island has one).
struct FrameTree {
  struct Crossing {
    int from_face, to_face, edge;
    double sign;       // crossing_sign of the halfedge in from_face
    double unfolding;  // unfolding_rotation of that halfedge
  };
  std::vector<Crossing> crossings;
  size_t tree_size = 0;  // crossings[0, tree_size) span the faces
  size_t faces = 0;
};
FrameTree frame_tree(const TriMesh& mesh, const LocalFrames& frames);

std::vector<double> propagate_frames(const FrameTree& tree, const std::vector<double>& edge_rotation);
std::vector<double> propagate_frames(const TriMesh& mesh, const LocalFrames& frames,
                                     const std::vector<double>& edge_rotation);

// Largest disagreement (radians, mod 2 pi) over every interior edge between
// theta_g and theta_f + unfolding + w. Zero up to round-off exactly when the
// step-1 rows hold around every vertex and hole.
double max_transport_mismatch(const FrameTree& tree, const std::vector<double>& edge_rotation,
                              const std::vector<double>& theta);
double max_transport_mismatch(const TriMesh& mesh, const LocalFrames& frames,
                              const std::vector<double>& edge_rotation,
                              const std::vector<double>& theta);

}  // namespace cuv
