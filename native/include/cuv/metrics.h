#pragma once
// Figures computed from the UVs alone: signed areas and distortion.

#include <vector>

#include "cuv/local_frames.h"
#include "cuv/result.h"
#include "cuv/types.h"

namespace cuv {

// Signed UV area of face f (positive = same orientation as in 3D).
double signed_uv_area(const TriMesh& mesh, const MatX2d& uv, TriMesh::FaceHandle f);

// Faces with signed UV area <= 0.
std::vector<int> flipped_faces(const TriMesh& mesh, const MatX2d& uv);

// Per-face singular values of the Jacobian local frame -> UV, after scaling
// the UVs so that the total UV area equals the total 3D area.
struct FaceDistortion {
  std::vector<double> sigma_max, sigma_min;
};
FaceDistortion face_distortion(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv);

// Area-weighted sums (not yet divided by the total area) over one island,
// so several islands can be combined.
struct DistortionSums {
  double conformal = 0, isometric = 0, area = 0;
  void add(const DistortionSums& o) {
    conformal += o.conformal;
    isometric += o.isometric;
    area += o.area;
  }
  Distortion mean() const;
};
DistortionSums distortion_sums(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv);
DistortionSums distortion_sums(const LocalFrames& frames, const FaceDistortion& d);

// Faces that the map has all but collapsed: a Jacobian determinant (at the
// map's mean scale, face_distortion) under kCollapsed. Float32 stores them
// as zero area, or flipped; flipped faces may be among them.
constexpr double kCollapsed = 1e-8;
std::vector<int> collapsed_faces(const FaceDistortion& d);
std::vector<int> collapsed_faces(const TriMesh& mesh, const LocalFrames& frames, const MatX2d& uv);

}  // namespace cuv
