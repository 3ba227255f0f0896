#pragma once
// Synthetic meshes for the tests, each with a known answer.

#include <functional>
#include <vector>

#include "cuv/unwrap.h"

namespace cuv_test {

// (n+1)^2 vertices on [0,1]^2, lifted by height(x, y); 2 n^2 triangles.
cuv::MeshInput grid(int n, const std::function<double(double, double)>& height = nullptr);

// Chains on grid(n): vertex (s, r) is r (n+1) + s. The grid's diagonals run
// from (s, r) to (s+1, r+1), so its triangles form a triangular lattice.
int grid_vertex(int n, int s, int r);
std::vector<int> grid_row(int n, int r, int s0, int s1);
std::vector<int> grid_column(int n, int s, int r0, int r1);
// A closed hexagon of side k along edges and diagonals, lower-left corner
// (s0, r0), counter-clockwise.
std::vector<int> grid_hexagon(int n, int s0, int r0, int k);

// A planar grid with interior vertices moved randomly in the plane, then
// rotated into a general plane of 3D: flat but irregular.
cuv::MeshInput irregular_planar_grid(int n, unsigned seed);

// The grid rolled onto a cylinder of radius r over `sweep` radians: a disk
// that is developable.
cuv::MeshInput cylinder_patch(int n, double radius, double sweep);

// A closed tube (around the z axis) of `rings` x `sectors`, cut by one seam
// along its length: developable, two islands' worth of boundary glued.
cuv::MeshInput open_tube_with_seam(int rings, int sectors);

// A sector of a cone (apex excluded): developable, a disk.
cuv::MeshInput cone_patch(int n, double half_angle, double sweep);

// A flat annulus and a curved one (a band on a sphere): one hole each.
cuv::MeshInput planar_annulus(int rings, int sectors);
cuv::MeshInput spherical_band(int rings, int sectors);

// A unit sphere with a hole of polar radius `hole` around the north pole:
// with a small hole it flips triangles without re-weighting.
cuv::MeshInput sphere_with_hole(int rings, int sectors, double hole);

// A mushroom, open at the bottom of its stem: the surface of revolution of a
// profile from the top of the cap (a pole) over its rim, along the underside
// rising towards the stem, and down the stem. `underside`: a ring where the
// surface faces down.
cuv::MeshInput mushroom(int sectors, std::vector<int>& underside);

// Closed surfaces: an octahedron (genus 0), a torus (genus 1).
cuv::MeshInput octahedron();
cuv::MeshInput torus(int rings, int sectors);

}  // namespace cuv_test
