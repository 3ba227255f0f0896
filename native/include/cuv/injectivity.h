#pragma once
// Re-weighting against flipped triangles (paper §4.2): after each step-2
// solve, every face with signed UV area <= 0 gets a higher weight, every
// non-positive scale multiplier gets its weight multiplied by 10, and step 2
// is solved again on the same pattern (the Stitcher's in-place update:
// numeric refactorisation or a low-rank update), until nothing is flipped,
// the iteration limit is reached or (with the refinement on) the flips are
// few or stalled, see kFewFlips. Constraint rows stay hard throughout.
//
// How the weights grow (Options::reweighting):
//   multiplicative (default)  w *= 2 on each flipped face;
//   additive (the paper's)    w += flip_weight_increment (5) on each flipped face;
//   neighbourhood             w *= 2 on each flipped face and on its edge neighbours;
// every weight capped at kMaxFaceWeight.
// Why multiplicative: measured on the real meshes (tests/bench/reweighting.py,
// refinement off; 12 disk/holed meshes and 17 constrained cases that flip
// after step 2) it left the fewest flips, took the fewest iterations and the
// least step-2 time: 17 of 29 cases flip-free against 14 with +5 and 13 with
// neighbourhood growth, 640 iterations in all against 768 and 750 (e.g.
// lion-head 96 flips: +5 stalls at 12 after 40 iterations, x2 reaches 0 in
// 6; lion 15 -> 6, mech-holes-shark 25 -> 10; constrained lion-head and
// mushroom reach 0 only with x2). +5 grows too slowly on stubborn flips;
// neighbourhood growth is a little faster on unconstrained meshes (lion 5,
// lion-head 4) but stiffens whole regions against the hard constraint rows
// and is the worst of the three on the constrained cases (head, blob,
// three_peaks). On meshes where about a third of the faces flip (blade,
// ChineseDragon-10kv) no schedule gets near 0; that is the refinement's job.

#include <string>
#include <vector>

#include "cuv/options.h"
#include "cuv/stitch.h"

namespace cuv {

struct InjectivityOutcome {
  MatX2d uv;                 // per island vertex
  int iterations = 0;        // re-weighting solves after the first one
  std::vector<int> flipped;  // faces still flipped at the end
  int bad_scales = 0;        // multipliers still <= 0 at the end
  std::vector<double> seconds;  // wall time of each solve: the first, then one per later solve
};

// Growth per iteration of the multiplicative and neighbourhood schedules.
constexpr double kReweightingFactor = 2.0;
// No face weight grows past this, whatever the schedule: the stitch's
// augmented-Lagrangian weight rho is fixed at the first solve (1e4 x H's
// largest diagonal entry), and unbounded x2 growth (2^40 after 40
// iterations) left it too small against H for the constraint rows to
// converge ("constraints ... cannot all hold in the plane" on the
// constrained blob, head, ChineseDragon-10kv), and a cap of 4096 made the
// multiplier iterations slow (constrained blade: 58 s of step 2 against
// 1.8 s); 1000 keeps rho/H >= 10 and is above what the paper's +5 reaches
// in 40 iterations (201).
constexpr double kMaxFaceWeight = 1000.0;

// When the refinement stage follows (Options::refine), re-weighting stops
// early: once at most kFewFlips of the island's faces are flipped, or when
// the last kStallIterations (kStallIterationsWithoutRows without constraint
// rows) iterations have not brought the count below kProgress times what
// it was before them. The local repair
// (local_repair.h) clears a few small clusters for less than the
// re-weighting solves they would take: per real mesh the count falls by 10-40% an iteration at first, then
// creeps (bunny00 616 -> 35 in 7 iterations, then 28 more to reach 0;
// mannequin-devil 2366 -> 1 in 8, then stuck at 1 for 32; man stalls near
// 2000 from the 6th; with constraints the fall is slower and steadier). On
// the 13 real meshes of 10k faces or more, step 2 + repair summed over one
// run each: without constraints 4.3 s with this rule (at 0.1%), 2.6-3.4 s with a fixed
// 8 iterations, 3.8 s with the paper's 40, 26.7 s with none; with the
// benchmark's constraint sets 23-31 s against 43 s (8) and 34 s (40). A
// fixed count suits one kind of input; the rule is close to the best on both.
// The repair takes over at 1% of the faces: with constraint rows an
// iteration refactorises the coupled [u; v; alpha] system (2.5-3x a plain
// one) and the count falls slowly (step 2 + repair over the 15 benchmark
// meshes with their constraint sets: 17.8 s at 0.001, 14.6 s at 0.005,
// 13.8 s at 0.01; 0.02 sent bunny00 to the whole-island stage, 0.94 ->
// 3.8 s, with rows). Without rows 0.001 measured best before the repair's
// Hessian was in closed form (untangle_energy.h); since then 1% is: steps
// 1 + 2 + repair over the 13 real meshes of 10k faces or more, best of 3,
// 2.94 s at 0.001, 2.70 s at 0.005, 2.60 s at 0.01, 2.64 s at 0.02
// (bunny00 0.57 -> 0.43 s, lion 0.071 -> 0.060 s, armadillo 0.52 -> 0.46
// s), the isometric distortion within -4% .. +4% (bunny00 0.250 -> 0.260,
// lion 0.555 -> 0.531), all flip-free.
constexpr double kFewFlips = 0.01;
// With constraint rows the repair is tried first at 3% (solve_island.cpp):
// it leaves the map as it came if it fails, and re-weighting then goes on
// to kFewFlips (Reweighting::run resumes). Before the repair's lagged
// Newton solves, the 12 real constrained benchmark meshes of 10k faces or
// more, step 2 + repair, best of 2 interleaved: 7.00 s at 1% alone, 6.15 s
// at 2%, 6.73 s at 3% (2% against 1%: cylinder 0.73 -> 0.48 s, bear 0.35
// -> 0.23 s, diplodocus 1.40 -> 1.16 s; bunny00 0.76 -> 0.87 s, whose
// early try meets a cluster the rows hold and fails; bear_bis 0.30 ->
// 0.38 s, a larger cluster to untangle), and the isometric distortion was
// lower or the same on 10 of them (fewer re-weighting solves stiffen less:
// cylinder 0.219 -> 0.207). Without rows a re-weighting solve costs less
// than a larger repair: 2% and 3% were no faster on the 8 meshes that
// flip. With the lagged solves (untangle.cpp) 3% is the faster:
// tests/bench/ab.py, the 13 constrained meshes of 10k faces or more, each
// also renumbered twice, medians of 2: 6.02 -> 5.71 s (armadillo 0.368 ->
// 0.310 s, mannequin-devil 0.164 -> 0.143 s, diplodocus 0.233 -> 0.220 s;
// bear 0.079 -> 0.084 s), the isometric distortion up to 3% higher
// (mannequin-devil 1.25 -> 1.29, armadillo 0.749 -> 0.756) or lower
// (diplodocus 0.512 -> 0.508); at 4% and 5% lion-head's early try fails
// (0.07 -> 0.12 s), at 5% diplodocus's too.
constexpr double kEarlyFewFlips = 0.03;
constexpr size_t kStallIterations = 4;
constexpr double kProgress = 0.9;
// Without constraint rows the stall is judged over 3 iterations: on man the
// count hovers near 2000 from the second (2366, 2349, 2315, 2153), and the
// repair from the 5th iteration's map took 0.21 s against 0.27 s from the
// 7th's (CLI, best of 2 interleaved: solve 0.445 -> 0.357 s, isometric
// distortion 0.646 -> 0.637); the other 15 real meshes and 24 more took
// the same iterations but bull and cactus (0.079 -> 0.070 s, 0.012 ->
// 0.008 s). With rows the count falls slowly but steadily, and a shorter
// window stopped constrained man early into a repair of 5.8 s against 1.1.
constexpr size_t kStallIterationsWithoutRows = 3;

// Re-weighting that reaches the iteration limit with a multiplier still
// <= 0 (a constrained edge turned back) goes on with at most this many
// solves that raise those multipliers' weights alone: the local repair
// starts only from positive scales, and the whole-island stage it fell to
// instead failed. Constrained man (the benchmark's set) at a limit of 7 or
// 8: 2885 and 2777 faces left flipped after 3.9 and 5.4 s of it; one such
// solve and the local repair took 0.5 s. They are not counted as
// iterations (the faces' weights do not change).
constexpr int kScaleSolvesPastLimit = 5;

// The option's name in the case file ("additive", ...) and back; false for
// an unknown name.
const char* reweighting_name(Options::Reweighting schedule);
bool parse_reweighting(const std::string& name, Options::Reweighting& schedule);

// The re-weighting loop, resumable: run() solves and re-weights until at
// most `few_fraction` of the faces are flipped (or stalled, or the limit,
// or none); a later run() with a smaller fraction goes on from the same
// weights and the same Stitcher, and ends where one run to that fraction
// ends (the same iterations and flips, the map to round-off).
class Reweighting {
 public:
  Reweighting(Stitcher& stitcher, const TriMesh& mesh, const Options& options);
  const InjectivityOutcome& run(double few_fraction);

 private:
  template <class Step>
  void take(Step step, bool polish);

  Stitcher& stitcher_;
  const TriMesh& mesh_;
  const Options& options_;
  std::vector<double> face_weight_, scale_weight_;
  std::vector<char> mark_;
  std::vector<size_t> counts_;  // flipped faces after each solve
  std::vector<int> bad_;        // scale multipliers <= 0 after the last solve
  InjectivityOutcome out_;
};

// Re-weighting down to kFewFlips in one go.
InjectivityOutcome stitch_without_flips(Stitcher& stitcher, const TriMesh& mesh,
                                        const Options& options);

}  // namespace cuv
