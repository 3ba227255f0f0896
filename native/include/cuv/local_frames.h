#pragma once
// Each triangle laid out isometrically in its own 2D frame, x-axis along the
// face's reference halfedge (mesh.halfedge_handle(f)). Everything the two
// steps need from the 3D geometry comes from here.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "cuv/mesh.h"

namespace cuv {

struct LocalFrames {
  // corner k of face f is from_vertex of the k-th halfedge from the reference.
  std::vector<std::array<Eigen::Vector2d, 3>> corner;
  std::vector<std::array<double, 3>> angle;  // interior angle at corner k
  // Cotangent weight of halfedge k (angle opposite it). Slivers (an angle
  // below 1e-3 rad) get the cotangents of a slightly fatter triangle, so every
  // weight is bounded by about 1e3 and each face's energy stays positive
  // semi-definite (see local_frames.cpp).
  std::vector<std::array<double, 3>> cot;
  std::vector<double> area;                  // 3D area of face f
  std::vector<double> halfedge_angle;        // direction of halfedge h in face(h)'s frame
  std::vector<double> halfedge_corner_angle;  // angle at from_vertex(h) in face(h): a fan walk's step
};

LocalFrames compute_local_frames(const TriMesh& mesh);

// compute_local_frames in two parts, so that the faces' own frames can be
// computed beside the mesh's construction (build_and_prepare_island,
// solve_island.h): the frame of face f from its corners' positions (p[k]
// at from_vertex of face_halfedge(f, k)), into arrays sized by
// resize_face_frames; then, once every face has its frame, the halfedge
// arrays.
void resize_face_frames(LocalFrames& frames, size_t faces);
void set_face_frame(LocalFrames& frames, size_t f, const std::array<OpenMesh::Vec3d, 3>& p);
void set_halfedge_frames(const TriMesh& mesh, LocalFrames& frames);
// p for set_face_frame from the mesh itself.
std::array<OpenMesh::Vec3d, 3> face_corner_points(const TriMesh& mesh, TriMesh::FaceHandle f);

// The k-th halfedge of face f from its reference halfedge (k = 0, 1, 2).
TriMesh::HalfedgeHandle face_halfedge(const TriMesh& mesh, TriMesh::FaceHandle f, int k);

// Rotation of the frame across the edge of halfedge h, from face(h) to
// face(opposite(h)), that unfolds the two triangles isometrically.
double unfolding_rotation(const TriMesh& mesh, const LocalFrames& frames,
                          TriMesh::HalfedgeHandle h);

}  // namespace cuv
