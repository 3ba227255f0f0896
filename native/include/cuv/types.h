#pragma once
// Row-major Eigen aliases shared by the library, the CLI and the bindings.
// Row-major so that numpy buffers (and Blender's foreach_get) map without a copy.

#include <Eigen/Core>

namespace cuv {

using MatX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using MatX2i = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

// Corner UVs: row 3*t + k is the UV of corner k of triangle t.
using CornerUV = MatX2d;

}  // namespace cuv
