#pragma once
// The exact cyclic polygon with given side lengths (Pinelis 2005): the one
// polygon whose vertices lie on a circle. The paper's length-proportional
// sector angles only approximate it and would not close in step 2.

#include <optional>
#include <vector>

namespace cuv {

// A polygon on a circle: the arc of the circle each side spans (radians,
// positive, 2 pi in all; a side longer than the rest together may span more
// than pi, when the centre lies outside) and the circle's radius. Side i
// joins vertex i to vertex i+1, cyclically.
struct CyclicPolygon {
  std::vector<double> arcs;
  double radius = 0;
};

// The cyclic polygon with these sides. Throws InputError if there is none
// (the longest is not shorter than the sum of the others).
CyclicPolygon cyclic_polygon(const std::vector<double>& sides);

// Interior angle at vertex i (between side i-1 and side i) of the polygon
// whose sides span `arcs`: half the arc the other sides span.
std::vector<double> inscribed_angles(const std::vector<double>& arcs);

// cyclic_polygon's interior angles.
std::vector<double> cyclic_polygon_angles(const std::vector<double>& sides);

// The arcs nearest `arcs` (each moved in proportion to its size) under
// which every vertex with a fixed[i] takes that interior angle, still 2 pi
// in all: the same circle through the same vertices, spaced anew. Empty if
// the angles cannot all hold with every arc positive.
std::vector<double> arcs_with_fixed_angles(const std::vector<double>& arcs,
                                           const std::vector<std::optional<double>>& fixed);

}  // namespace cuv
