#include "cuv/frames.h"

#include <cmath>

#include "cuv/rotations.h"

namespace cuv {

FrameTree frame_tree(const TriMesh& mesh, const LocalFrames& frames) {
  FrameTree tree;
  tree.faces = mesh.n_faces();
  auto crossing = [&](TriMesh::HalfedgeHandle h) {
    const auto o = mesh.opposite_halfedge_handle(h);
    return FrameTree::Crossing{mesh.face_handle(h).idx(), mesh.face_handle(o).idx(), mesh.edge_handle(h).idx(),
                               crossing_sign(mesh, h), unfolding_rotation(mesh, frames, h)};
  };
  // the spanning tree, breadth first (the queue is the tree's own list)
  std::vector<char> done(mesh.n_faces(), 0);
  std::vector<int> queue;
  queue.reserve(mesh.n_faces());
  tree.crossings.reserve(mesh.n_edges());
  for (auto root : mesh.faces()) {
    if (done[root.idx()]) continue;
    done[root.idx()] = 1;
    queue.push_back(root.idx());
    for (size_t next = queue.size() - 1; next < queue.size(); ++next) {
      for (auto h : mesh.fh_range(mesh.face_handle(queue[next]))) {
        const auto o = mesh.opposite_halfedge_handle(h);
        if (mesh.is_boundary(o) || done[mesh.face_handle(o).idx()]) continue;
        done[mesh.face_handle(o).idx()] = 1;
        queue.push_back(mesh.face_handle(o).idx());
        tree.crossings.push_back(crossing(h));
      }
    }
  }
  tree.tree_size = tree.crossings.size();
  std::vector<char> in_tree(mesh.n_edges(), 0);
  for (const auto& c : tree.crossings) in_tree[c.edge] = 1;
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e) && !in_tree[e.idx()])
      tree.crossings.push_back(crossing(mesh.halfedge_handle(e, 0)));
  return tree;
}

std::vector<double> propagate_frames(const FrameTree& tree, const std::vector<double>& w) {
  std::vector<double> theta(tree.faces, 0.0);
  for (size_t k = 0; k < tree.tree_size; ++k) {
    const FrameTree::Crossing& c = tree.crossings[k];
    theta[c.to_face] = theta[c.from_face] + c.unfolding + c.sign * w[c.edge];
  }
  return theta;
}

std::vector<double> propagate_frames(const TriMesh& mesh, const LocalFrames& frames,
                                     const std::vector<double>& w) {
  return propagate_frames(frame_tree(mesh, frames), w);
}

double max_transport_mismatch(const FrameTree& tree, const std::vector<double>& w,
                              const std::vector<double>& theta) {
  double worst = 0;
  for (const FrameTree::Crossing& c : tree.crossings) {
    const double d = theta[c.to_face] - (theta[c.from_face] + c.unfolding + c.sign * w[c.edge]);
    const double turns = std::nearbyint(d / (2 * M_PI));  // (as std::remainder, and cheaper)
    worst = std::max(worst, std::abs(d - 2 * M_PI * turns));
  }
  return worst;
}

double max_transport_mismatch(const TriMesh& mesh, const LocalFrames& frames,
                              const std::vector<double>& w, const std::vector<double>& theta) {
  return max_transport_mismatch(frame_tree(mesh, frames), w, theta);
}

}  // namespace cuv
