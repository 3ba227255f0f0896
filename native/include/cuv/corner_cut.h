#pragma once
// The add-on's cut along seams (addon/constrained_uv/cut.py) in linear
// time: the add-on hands the solver a mesh already cut into UV vertices
// ("copies"), one per fan sector that seams separate, so that a tagged
// chain along a seam becomes one constraint per side. numpy needed a sort
// of the 3m triangle sides and two pointer-jumping union-finds for it
// (0.07 s at 75k faces); here the edge table's counting sort and one
// union-find do it.
//
// Sides are numbered 3 t + k (corner k of triangle t to corner k + 1), as
// corners are. Consecutive sides of one undirected edge (in side order)
// are joined unless the edge is a seam, so an edge used more than twice
// joins all its triangles and the solver names it, as does an edge whose
// triangles disagree in orientation.

#include <cstdint>
#include <vector>

#include "cuv/types.h"

namespace cuv {

struct CornerCut {
  std::vector<int64_t> copy_of_corner;      // 3m: copies numbered by their smallest corner
  std::vector<int64_t> island_of_triangle;  // m: islands numbered by their smallest triangle
  std::vector<int64_t> side_order;          // 3m: sides by edge (smaller, larger vertex), then by side
  std::vector<uint8_t> joined_side;         // 3m: the side is joined to another one
};

// F: vertex indices, non-negative. seams: sorted edge keys (seam_keys()).
CornerCut cut_corners(const MatX3i& F, const std::vector<uint64_t>& seams);

}  // namespace cuv
