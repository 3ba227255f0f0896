#pragma once
// What an unwrap returns. The same keys appear in the JSON report and in the
// dict of the Python module.

#include <map>
#include <string>
#include <vector>

#include "cuv/types.h"

namespace cuv {

struct IslandReport {
  int faces = 0;           // triangles in the island
  int boundary_loops = 0;  // 1 for a disk, 1 + holes otherwise
  int iterations = 0;      // re-weighting iterations used
  int flipped = 0;         // triangles still flipped at the end
  std::string stage = "reweighting";  // what produced the UVs (refine_stage.h lists them)
  int refine_iterations = 0;
  // symmetric Dirichlet energy per area (4 = isometric) before and after the refinement stage
  double energy_before = 0, energy_after = 0;
};

struct Distortion {
  double conformal = 0;  // area-weighted mean of sigma1/sigma2 (1 = conformal)
  double isometric = 0;  // area-weighted mean of (s1-1)^2+(s2-1)^2, UV area normalised to 3D area
};

// One per input constraint, measured on the output UVs.
struct ConstraintReport {
  std::string type;
  double residual = 0;  // relative to the chain's size; radians for angles; UV distance for pins
  bool satisfied = false;  // residual < 1e-6
};

struct Result {
  CornerUV uv;                       // 3*m rows: per triangle corner
  std::vector<int> island_of_face;   // island index per triangle
  std::vector<IslandReport> islands;
  std::vector<int> flipped_faces;    // triangle indices with signed UV area <= 0
  int iterations = 0;                // max over islands
  std::vector<ConstraintReport> constraints;
  Distortion distortion;
  std::map<std::string, double> timings;  // seconds per stage, summed over islands
  // Finer figures inside the stages (solve_island.h lists the keys), summed
  // over islands; not part of `timings`, whose stages add up to the total.
  std::map<std::string, double> profile;
  // Seconds of re-weighting iteration k (k = 0 is the first after the
  // initial solve), summed over the islands that ran it.
  std::vector<double> step2_iterations;
};

}  // namespace cuv
