#pragma once
// Repairing flipped faces where they are. The faces step 2 leaves flipped
// sit in clusters (a finger tip, an ear, the end of a seam), a small part of
// the island. The vertices within a few edge rings of them are set free,
// every other vertex stays where step 2 put it, and that patch alone is
// untangled and then refined (untangle.h, refine.h) with the constraint rows
// that touch it still hard: a row on a free vertex stays a row, a scale
// multiplier shared with rows outside the patch keeps its value, and the
// patch's fixed vertices become pins. The free vertices split into
// clusters that no face joins, each repaired on its own (man: 2149 flipped
// faces in one 12k-face patch took 54 Newton steps on the whole of it).
// A cluster's patch grows (2, 4, 8, ... rings; a size skipped after a stuck one)
// while it fails, up to half the island; past that the whole-island stage
// (refine_stage) takes over.
// (A stuck cluster, see StuckCluster, may stop sooner.)
// A cluster alone in its round has the next round (its patch at twice the
// rings) run beside it on the island's second thread (or after it, on
// one), kept if this round fails or has not come right after yield_after
// untangling iterations (else this round runs again in full): the same
// result on one thread or two, sooner on two.
// Faces outside the patches do not move, so the result is flip-free when
// the patches' faces are; a patch is taken only if each of its faces is
// positive by a margin that float32 storage keeps.

#include <vector>

#include "cuv/edge_rows.h"
#include "cuv/face_system.h"
#include "cuv/options.h"
#include "cuv/types.h"

namespace cuv {

struct LocalRepair {
  bool success = false;
  std::vector<int> sizes;  // the rings of each round tried, in turn (growing)
  int faces = 0;       // the largest patch tried
  int iterations = 0;  // untangling and refinement iterations, every attempt
  int tails = 0;       // patches whose last short faces came right on a sub-patch
  // the most any cluster's patch took (or was tried with)
  int rings() const { return sizes.empty() ? 0 : sizes.back(); }
};

// A cluster whose untangling unflips no face at all is stuck: the rows
// hold it at that size. Where the caller can go on another way (the early
// try, before re-weighting resumes) the repair gives up on it; else its
// patch grows like any other that failed, but by two sizes at once
// (constrained man: two clusters of 490 faces, one stuck at 2 and 4 rings,
// both repaired at 8, where the whole-island stage failed after 4 s).
enum class StuckCluster { give_up, grow };

// Untangling iterations a round gets before it yields to the next round
// run beside it, where that one succeeds (bunny00: its 616 flipped faces
// fail at 2 rings after 48 Newton steps, and come right at 4 in 29; CLI,
// best of 3 interleaved: solve 0.320 -> 0.297 s, the repair 0.093 ->
// 0.080 s; the other 15 real meshes, with or without the constraint sets,
// the same maps).
constexpr int kYieldAfter = 20;

// faces: face_geometry(mesh, frames). rows: the island's step-2 rows with
// its pins (build_edge_rows(..., true)), which uv satisfies. On success uv
// is repaired and flipped cleared; on failure uv keeps the clusters that
// were repaired and flipped lists the faces still flipped.
LocalRepair repair_flips_locally(const TriMesh& mesh, const std::vector<FaceGeometry>& faces,
                                 const EdgeRows& rows, const Options& options, MatX2d& uv,
                                 std::vector<int>& flipped, StuckCluster on_stuck = StuckCluster::grow,
                                 int yield_after = kYieldAfter);

}  // namespace cuv
