#include "cuv/frames.h"

#include <cmath>
#include <queue>

#include "cuv/rotations.h"

namespace cuv {
namespace {

double transported(const TriMesh& mesh, const LocalFrames& frames,
                   const std::vector<double>& w, double theta_f, TriMesh::HalfedgeHandle h) {
  return theta_f + unfolding_rotation(mesh, frames, h) +
         crossing_sign(mesh, h) * w[mesh.edge_handle(h).idx()];
}

}  // namespace

std::vector<double> propagate_frames(const TriMesh& mesh, const LocalFrames& frames,
                                     const std::vector<double>& w) {
  std::vector<double> theta(mesh.n_faces(), 0.0);
  std::vector<char> done(mesh.n_faces(), 0);
  for (auto root : mesh.faces()) {  // one tree per dual component (islands have one)
    if (done[root.idx()]) continue;
    done[root.idx()] = 1;
    std::queue<TriMesh::FaceHandle> queue;
    queue.push(root);
    while (!queue.empty()) {
      const auto f = queue.front();
      queue.pop();
      for (auto h : mesh.fh_range(f)) {
        const auto o = mesh.opposite_halfedge_handle(h);
        if (mesh.is_boundary(o)) continue;
        const auto g = mesh.face_handle(o);
        if (done[g.idx()]) continue;
        done[g.idx()] = 1;
        theta[g.idx()] = transported(mesh, frames, w, theta[f.idx()], h);
        queue.push(g);
      }
    }
  }
  return theta;
}

double max_transport_mismatch(const TriMesh& mesh, const LocalFrames& frames,
                              const std::vector<double>& w, const std::vector<double>& theta) {
  double worst = 0;
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    const auto f = mesh.face_handle(h);
    const auto g = mesh.face_handle(mesh.opposite_halfedge_handle(h));
    const double d = theta[g.idx()] - transported(mesh, frames, w, theta[f.idx()], h);
    worst = std::max(worst, std::abs(std::remainder(d, 2 * M_PI)));
  }
  return worst;
}

}  // namespace cuv
