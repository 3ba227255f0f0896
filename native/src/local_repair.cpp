#include "cuv/local_repair.h"

#include <algorithm>

#include "cuv/face_system.h"
#include "cuv/refine.h"
#include "cuv/row_projector.h"
#include "cuv/untangle.h"

namespace cuv {
namespace {

// SLIM iterations on a repaired patch. Measured on the real meshes after 3,
// 5 and 8 re-weighting iterations (armadillo, bunny00, diplodocus, man,
// mannequin-devil): 3 iterations left the same isometric distortion as 10
// or 100 (within 0.01; often lower, since SLIM lowers the symmetric
// Dirichlet energy instead) at a fraction of the time.
constexpr int kPatchRefineIterations = 3;

// The faces that touch a free vertex, over their own vertex numbering.
struct Patch {
  std::vector<FaceGeometry> faces;  // corners numbered in `vertex`
  std::vector<int> face;            // island face of each patch face
  std::vector<int> vertex;          // island vertex of each patch vertex
  std::vector<int> local;           // patch vertex of each island vertex, -1 outside
};

// Vertices within `rings` edge rings of the flipped faces' corners.
std::vector<char> free_vertices(const TriMesh& mesh, const std::vector<int>& flipped, int rings) {
  std::vector<char> free(mesh.n_vertices(), 0);
  std::vector<int> frontier, next;
  for (int f : flipped)
    for (auto v : mesh.fv_range(mesh.face_handle(f)))
      if (!free[v.idx()]) {
        free[v.idx()] = 1;
        frontier.push_back(v.idx());
      }
  for (int r = 0; r < rings && !frontier.empty(); ++r) {
    next.clear();
    for (int v : frontier)
      for (auto w : mesh.vv_range(mesh.vertex_handle(v)))
        if (!free[w.idx()]) {
          free[w.idx()] = 1;
          next.push_back(w.idx());
        }
    frontier.swap(next);
  }
  return free;
}

Patch make_patch(const std::vector<FaceGeometry>& island_faces, const std::vector<char>& free) {
  Patch p;
  p.local.assign(free.size(), -1);
  for (size_t f = 0; f < island_faces.size(); ++f) {
    const FaceGeometry& d = island_faces[f];
    if (!free[d.v[0]] && !free[d.v[1]] && !free[d.v[2]]) continue;
    FaceGeometry local = d;
    for (int k = 0; k < 3; ++k) {
      int& l = p.local[d.v[k]];
      if (l < 0) {
        l = static_cast<int>(p.vertex.size());
        p.vertex.push_back(d.v[k]);
      }
      local.v[k] = l;
    }
    p.faces.push_back(local);
    p.face.push_back(static_cast<int>(f));
  }
  return p;
}

// The island's rows that touch a free vertex, over the patch's unknowns
// [u; v; free scales]: a scale stays free only if every row it appears in is
// kept (else it keeps its value alpha), and each fixed patch vertex is pinned
// where it is.
EdgeRows patch_rows(const EdgeRows& rows, int n, const Patch& patch, const std::vector<char>& free,
                    const Eigen::VectorXd& alpha, const MatX2d& uv) {
  const Eigen::SparseMatrix<double>& C = rows.C;
  std::vector<int> row_of(C.rows(), -1);
  for (int c = 0; c < 2 * n; ++c)
    if (free[c % n])
      for (Eigen::SparseMatrix<double>::InnerIterator it(C, c); it; ++it) row_of[it.row()] = 0;
  EdgeRows out;
  for (Eigen::Index r = 0; r < C.rows(); ++r)
    if (row_of[r] == 0) {
      row_of[r] = static_cast<int>(out.owner.size());
      out.owner.push_back(rows.owner[r]);
    }
  std::vector<int> scale_of(rows.scales, -1);
  for (int a = 0; a < rows.scales; ++a) {
    bool all_kept = true, any = false;
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, 2 * n + a); it; ++it) {
      any = true;
      all_kept = all_kept && row_of[it.row()] >= 0;
    }
    if (any && all_kept) scale_of[a] = out.scales++;
  }
  const int nl = static_cast<int>(patch.vertex.size());
  std::vector<double> d(out.owner.size());
  for (Eigen::Index r = 0; r < C.rows(); ++r)
    if (row_of[r] >= 0) d[row_of[r]] = rows.d(r);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int c = 0; c < C.cols(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, c); it; ++it) {
      const int r = row_of[it.row()];
      if (r < 0) continue;
      if (c >= 2 * n) {
        const int a = c - 2 * n;
        if (scale_of[a] >= 0) triplets.emplace_back(r, 2 * nl + scale_of[a], it.value());
        else d[r] -= it.value() * alpha(a);
        continue;
      }
      const int v = c % n, axis = c / n, l = patch.local[v];
      if (l >= 0) triplets.emplace_back(r, axis * nl + l, it.value());
      else d[r] -= it.value() * uv(v, axis);  // (a row's vertices are all in the patch)
    }
  for (int l = 0; l < nl; ++l) {
    const int v = patch.vertex[l];
    if (free[v]) continue;
    for (int axis = 0; axis < 2; ++axis) {
      triplets.emplace_back(static_cast<int>(d.size()), axis * nl + l, 1.0);
      d.push_back(uv(v, axis));
      out.owner.push_back(-1);
    }
  }
  out.C.resize(static_cast<Eigen::Index>(d.size()), 2 * nl + out.scales);
  out.C.setFromTriplets(triplets.begin(), triplets.end());
  out.d = Eigen::Map<Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  return out;
}

// Positive with room to spare. The add-on stores UVs as float32 (6e-8
// relative steps); untangling only to a positive area, a needle (the
// catalogue's BI-05d, relative height 1e-9) came out with 1e-12 of the
// island's area and flipped when rounded, and so did a 179.9-degree sliver
// on mannequin-devil. An area above kMargin x its longest edge x the
// island's diagonal survives the rounding.
constexpr double kMargin = 1e-7;
bool clearly_positive(const TriMesh& mesh, const MatX2d& uv, int f, double diagonal) {
  auto fv = mesh.cfv_iter(mesh.face_handle(f));
  const int a = (fv++)->idx(), b = (fv++)->idx(), c = fv->idx();
  const Eigen::Vector2d e1 = uv.row(b) - uv.row(a), e2 = uv.row(c) - uv.row(a), e3 = e2 - e1;
  const double longest = std::max({e1.norm(), e2.norm(), e3.norm()});
  return 0.5 * (e1.x() * e2.y() - e1.y() * e2.x()) > kMargin * longest * diagonal;
}

// The untangling's target for each patch face: the Jacobian determinant
// (UV area / 3D area) at which clearly_positive holds for a UV triangle of
// its 3D shape.
std::vector<double> least_determinants(const TriMesh& mesh, const Patch& patch, double diagonal) {
  std::vector<double> out(patch.face.size());
  for (size_t k = 0; k < patch.face.size(); ++k) {
    double longest = 0;
    for (auto h : mesh.fh_range(mesh.face_handle(patch.face[k])))
      longest = std::max(longest, mesh.calc_edge_length(h));
    out[k] = kMargin * longest * diagonal / patch.faces[k].area;
  }
  return out;
}

}  // namespace

LocalRepair repair_flips_locally(const TriMesh& mesh, const std::vector<FaceGeometry>& island_faces,
                                 const EdgeRows& rows, const Options& options, MatX2d& uv,
                                 std::vector<int>& flipped) {
  LocalRepair out;
  if (flipped.empty() || options.untangle_iterations <= 0) return out;
  const int n = static_cast<int>(mesh.n_vertices());
  Eigen::VectorXd alpha;
  if (rows.scales) {
    const RowProjector projector(rows);
    if (!projector.ok()) return out;
    const Eigen::VectorXd x = projector.with_alpha(uv);
    alpha = x.tail(rows.scales);
    // a constrained edge turned back is not a local defect
    if (!(projector.violation(x) < 1e-9) || !(alpha.array() > 0).all()) return out;
  }
  const double diagonal = (uv.colwise().maxCoeff() - uv.colwise().minCoeff()).norm();
  const size_t largest = island_faces.size() / 2;
  for (int rings = 2;; rings *= 2) {
    const std::vector<char> free = free_vertices(mesh, flipped, rings);
    const Patch patch = make_patch(island_faces, free);
    if (patch.faces.size() > largest) break;  // the whole-island stage does better
    out.rings = rings;
    out.faces = static_cast<int>(patch.faces.size());
    const EdgeRows local_rows = patch_rows(rows, n, patch, free, alpha, uv);
    const int nl = static_cast<int>(patch.vertex.size());
    MatX2d start(nl, 2);
    for (int l = 0; l < nl; ++l) start.row(l) = uv.row(patch.vertex[l]);
    const std::vector<double> min_det = least_determinants(mesh, patch, diagonal);
    const UntangleResult u =
        untangle(patch.faces, nl, local_rows, start, options.untangle_iterations, &min_det);
    out.iterations += u.iterations;
    // no face came right: the flips are held by the constraint rows or far
    // reaching (constrained man: 0 of 988 in 40 iterations at 2, 4, 8 and 16
    // rings), and a larger patch would only cost more
    if (!u.success && u.flipped_best >= u.flipped_start) break;
    if (!u.success) continue;
    const RefineResult r = refine_flip_free(
        patch.faces, nl, local_rows, u.uv,
        std::min(kPatchRefineIterations, options.refine_iterations), options.refine_tolerance);
    out.iterations += r.iterations;
    // the refined patch if it is better and keeps the margin, else the untangled one
    const bool refined = r.success && r.energy_end <= r.energy_start;
    for (const MatX2d* local_uv : {refined ? &r.uv : nullptr, &u.uv}) {
      if (!local_uv) continue;
      MatX2d repaired = uv;
      for (int l = 0; l < nl; ++l)
        if (free[patch.vertex[l]]) repaired.row(patch.vertex[l]) = local_uv->row(l);
      bool clear = true;
      for (int f : patch.face) clear = clear && clearly_positive(mesh, repaired, f, diagonal);
      if (clear) {
        uv = std::move(repaired);
        flipped.clear();
        out.success = true;
        return out;
      }
    }
  }
  return out;
}

}  // namespace cuv
