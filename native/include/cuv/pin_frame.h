#pragma once
// Two pins or more fix an island's rotation and scale (method.md). The
// island is solved from step 2 on in the pins' frame: the similarity that
// best maps a free solution's pinned vertices onto the pins, pins at
// (p - centre) / scale, which a map of the mesh's own size meets; the UVs
// come back as centre + scale * uv. Held at their UVs in the mesh's own
// units instead, two pins 0.54 apart on armadillo (its map puts them 152
// apart) took 12.9 s, 12.5 of them untangling and refining the crushed
// island.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"
#include "cuv/types.h"

namespace cuv {

struct PinFrame {
  double angle = 0, scale = 1;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

// What the fit may turn: `free` any rotation; `half` a half turn alone (an
// axis holds the rotation, modulo pi: the pins may reverse it); `none`
// nothing (a rigid constraint holding two pins has fixed it already).
enum class PinTurn { free, half, none };

PinFrame fit_pins(const MatX2d& uv, const std::vector<PinTarget>& pins, PinTurn turn);

IslandConstraints in_pin_frame(const IslandConstraints& constraints, const PinFrame& frame);

// A constraint whose edges hold their directions (a line, a shape, a
// region, an angle's edge) and two pinned vertices fixes the rotation
// outright: the pins' direction is where the edges between them must point.
// Returns the turn of every frame that makes it so, from the two pins of
// one constraint farthest apart, or nothing if no constraint holds two pins
// at different places. (A least-squares fit of the rotation to every pin
// misses that direction by a little, and step 2 found the pins and the
// constraint in conflict, however well the pins agreed with the mesh.)
std::optional<double> turn_to_pinned_edges(const TriMesh& mesh, const LocalFrames& frames,
                                           const std::vector<double>& theta,
                                           const IslandConstraints& constraints);

}  // namespace cuv
