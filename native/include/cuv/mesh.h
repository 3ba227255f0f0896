#pragma once
// The OpenMesh type every stage works on: a triangle mesh in double precision.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace cuv {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

}  // namespace cuv
