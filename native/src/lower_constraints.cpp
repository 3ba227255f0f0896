#include "cuv/lower_constraints.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <queue>
#include <set>

#include "cuv/angle_folds.h"
#include "cuv/chains.h"
#include "cuv/cyclic_polygon.h"
#include "cuv/errors.h"
#include "cuv/fan_walk.h"
#include "cuv/shape_outline.h"
#include "cuv/union_find.h"

namespace cuv {
namespace {

using Halfedge = TriMesh::HalfedgeHandle;
constexpr double kTwoPi = 2 * M_PI;

// Direction of halfedge h in the frame of the face on its left (or, on the
// boundary, of the opposite face, reversed), and that face.
std::pair<TriMesh::FaceHandle, double> local_direction(const TriMesh& mesh,
                                                       const LocalFrames& frames, Halfedge h) {
  if (!mesh.is_boundary(h)) return {mesh.face_handle(h), frames.halfedge_angle[h.idx()]};
  const Halfedge o = mesh.opposite_halfedge_handle(h);
  return {mesh.face_handle(o), frames.halfedge_angle[o.idx()] + M_PI};
}

class Lowering {
 public:
  Lowering(const MeshInput& input, const std::vector<Island>& islands,
           const std::vector<PreparedIsland>& prepared)
      : input_(input), islands_(islands), prepared_(prepared),
        index_(index_constraint_edges(islands, input.constraints, static_cast<int>(input.vertices.rows()))) {
    out_.resize(islands.size());
    for (size_t i = 0; i < islands.size(); ++i) {
      out_[i].zero_edge.assign(islands[i].mesh.n_edges(), -1);
      out_[i].hole_replaced.assign(prepared[i].topology.loops.size(), 0);
      for (size_t l = 0; l < prepared[i].topology.loops.size(); ++l)
        for (Halfedge h : prepared[i].topology.loops[l]) loop_of_halfedge_[{int(i), h.idx()}] = int(l);
    }
  }

  std::vector<IslandConstraints> run() {
    const auto& cs = input_.constraints;
    for (size_t i = 0; i < cs.size(); ++i) check_indices(int(i), cs[i]);
    // Each pass names every constraint it cannot take at once (errors.h);
    // a failed one's partial rows do not matter, as nothing is returned.
    // Pass 1: every edge with a fixed (zero) extra rotation, so that the
    // dual paths of pass 2 can avoid them.
    sides_.resize(cs.size());
    std::vector<InputError> errors;
    for (size_t i = 0; i < cs.size(); ++i) collect(errors, [&] { fix_edges(int(i), cs[i]); });
    throw_together(errors);
    check_fully_fixed_vertices(errors);
    for (size_t i = 0; i < cs.size(); ++i) collect(errors, [&] { lower(int(i), cs[i]); });
    throw_together(errors);
    check_angle_folds();
    return std::move(out_);
  }

 private:
  std::string name(int ci) const { return describe_constraint(ci, input_.constraints[ci]); }
  [[noreturn]] void fail(int ci, const std::string& what) const { throw InputError(name(ci) + ": " + what); }

  template <typename F>
  static void collect(std::vector<InputError>& errors, F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      errors.push_back(e);
    }
  }

  void check_indices(int ci, const Constraint& c) const {
    const int n = static_cast<int>(input_.vertices.rows());
    const int m = static_cast<int>(input_.triangles.rows());
    auto vertex = [&](int v) {
      if (v < 0 || v >= n) fail(ci, "vertex " + std::to_string(v) + " is out of range 0.." + std::to_string(n - 1));
    };
    for (int v : c.vertices) vertex(v);
    for (int f : c.faces)
      if (f < 0 || f >= m) fail(ci, "face " + std::to_string(f) + " is out of range 0.." + std::to_string(m - 1));
    switch (c.type) {
      case ConstraintType::Line:
        if (c.vertices.size() < 2) fail(ci, "a line needs at least 2 vertices");
        break;
      case ConstraintType::Circle:
        if (c.vertices.size() < 3) fail(ci, "a circle needs at least 3 vertices");
        break;
      case ConstraintType::Shape:
        if (c.vertices.size() < (c.closed ? 3u : 2u)) fail(ci, "a shape needs at least 2 vertices (3 when closed)");
        break;
      case ConstraintType::Angle:
        for (const auto& e : c.edges) {
          vertex(e[0]);
          vertex(e[1]);
          if (!index_.count(EdgeKey(e[0], e[1])))
            fail(ci, "(" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ") is not a mesh edge");
        }
        break;
      case ConstraintType::Pin:
        vertex(c.vertex);
        break;
      case ConstraintType::Region:
        if (c.faces.empty()) fail(ci, "a region needs at least one face");
        break;
    }
  }

  // ---- pass 1 -----------------------------------------------------------

  void zero(int ci, int island, Halfedge h) {
    const TriMesh& mesh = islands_[island].mesh;
    int& owner = out_[island].zero_edge[mesh.edge_handle(h).idx()];
    if (owner < 0) owner = ci;
  }

  void fix_edges(int ci, const Constraint& c) {
    switch (c.type) {
      case ConstraintType::Line:
      case ConstraintType::Circle:
      case ConstraintType::Shape:
        sides_[ci] = find_chain_sides(islands_, index_, c.vertices, c.closed, name(ci));
        for (const ChainSide& s : sides_[ci])
          for (Halfedge h : s.halfedges) zero(ci, s.island, h);
        break;
      case ConstraintType::Angle:
        for (const auto& e : c.edges) {
          const auto found = find_directed_edge(islands_, index_, e[0], e[1]);
          angle_edges_[ci].push_back(found.front());
          zero(ci, found.front().first, found.front().second);
        }
        if (angle_edges_[ci][0].first != angle_edges_[ci][1].first)
          fail(ci, "the two edges lie in different islands (a seam separates them)");
        break;
      case ConstraintType::Region:
        fix_region_edges(ci, c);
        break;
      case ConstraintType::Pin:
        break;
    }
  }

  // An inner vertex all of whose edges constraints fix keeps its 3D angles:
  // step 1 turns no face there. Unless they sum to a full turn already, no
  // map holds, and the constraints that fix its edges are named (step 1
  // would only find its vertex row missing, with no constraint to blame).
  // A region's inner vertices are its own check's (lower_region).
  void check_fully_fixed_vertices(std::vector<InputError>& errors) const {
    for (size_t i = 0; i < islands_.size(); ++i) {
      const TriMesh& mesh = islands_[i].mesh;
      const std::vector<int>& fixed = out_[i].zero_edge;
      std::vector<char> seen(mesh.n_vertices(), 0);
      for (auto e : mesh.edges()) {
        if (fixed[e.idx()] < 0) continue;
        const Halfedge h0 = mesh.halfedge_handle(e, 0);
        for (auto v : {mesh.from_vertex_handle(h0), mesh.to_vertex_handle(h0)}) {
          if (seen[v.idx()] || mesh.is_boundary(v)) continue;
          seen[v.idx()] = 1;
          std::set<int> owners;
          for (Halfedge h : mesh.voh_range(v)) owners.insert(fixed[mesh.edge_handle(h).idx()]);
          if (owners.count(-1) || std::any_of(owners.begin(), owners.end(), [&](int ci) {
                return input_.constraints[ci].type == ConstraintType::Region;  // (its own check names it)
              }))
            continue;
          const double sum = walk_arc(mesh, prepared_[i].frames, mesh.halfedge_handle(v), Halfedge()).angle_sum;
          if (std::abs(kTwoPi - sum) < 1e-9) continue;
          const std::string at = "vertex " + std::to_string(source(int(i), v));
          const std::string why = " cannot change: they sum to " + std::to_string(sum * 180 / M_PI) +
                                  " degrees, not 360; refine the mesh there or relax them";
          if (owners.size() == 1)
            errors.emplace_back(name(*owners.begin()) + ": every edge at " + at + " lies on it, so the angles around it" + why);
          else
            errors.emplace_back("constraints " + index_list(owners) + ": every edge at " + at +
                                " lies on one of them, so the angles around it" + why);
        }
      }
    }
  }

  // Island face handle of each region face; zero w on edges inside the region.
  void fix_region_edges(int ci, const Constraint& c) {
    std::map<int, std::pair<int, int>> where;  // input face -> (island, island face)
    for (const Island& island : islands_)
      for (size_t k = 0; k < island.triangles.size(); ++k) where[island.triangles[k]] = {island.index, int(k)};
    int island = -1;
    std::vector<char>& in_region = region_faces_[ci];
    for (int f : c.faces) {
      const auto [i, k] = where.at(f);
      if (island >= 0 && i != island) fail(ci, "its faces lie in different islands (a seam separates them)");
      island = i;
      if (in_region.empty()) in_region.assign(islands_[i].mesh.n_faces(), 0);
      in_region[k] = 1;
    }
    region_island_[ci] = island;
    const TriMesh& mesh = islands_[island].mesh;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e)) continue;
      const auto h = mesh.halfedge_handle(e, 0);
      if (in_region[mesh.face_handle(h).idx()] &&
          in_region[mesh.face_handle(mesh.opposite_halfedge_handle(h)).idx()])
        zero(ci, island, h);
    }
  }

  // ---- pass 2 -----------------------------------------------------------

  void lower(int ci, const Constraint& c) {
    switch (c.type) {
      case ConstraintType::Line: return lower_line(ci, c);
      case ConstraintType::Circle: return lower_circle(ci);
      case ConstraintType::Shape: return lower_shape(ci, c);
      case ConstraintType::Angle: return lower_angle(ci, c);
      case ConstraintType::Region: return lower_region(ci);
      case ConstraintType::Pin: return lower_pin(ci, c);
    }
  }

  int source(int island, TriMesh::VertexHandle v) const { return islands_[island].source_vertex[v.idx()]; }

  // Row: the UV angle on the chain's left at the vertex between h_in (a->v)
  // and h_out (v->b) equals left_target; where the left side leaves the
  // surface, the right side gets 2 pi - left_target (angles in the plane).
  void add_vertex_angle_row(int ci, int island, Halfedge h_in, Halfedge h_out, double left_target) {
    const TriMesh& mesh = islands_[island].mesh;
    const LocalFrames& frames = prepared_[island].frames;
    const Halfedge back = mesh.opposite_halfedge_handle(h_in);
    AngleRow row;
    row.owner = ci;
    row.owner_name = name(ci);
    ArcWalk walk = walk_arc(mesh, frames, h_out, back);
    row.target = left_target;
    if (!walk.complete) {
      walk = walk_arc(mesh, frames, back, h_out);
      row.target = kTwoPi - left_target;
    }
    if (!walk.complete) throw SolverError(name(ci) + ": no side of the chain lies in the surface");
    row.crossed = walk.crossed;
    row.fixed_angle = walk.angle_sum;
    row.where = "at vertex " + std::to_string(source(island, mesh.from_vertex_handle(h_out)));
    if (walk.faces == 1) {
      row.where += " (inside the single triangle " +
                   std::to_string(islands_[island].triangles[walk.first_face.idx()]) + ")";
    }
    out_[island].rows.push_back(std::move(row));
  }

  // Angle rows along one side of a chain. left_angle[k] is the target at
  // chain vertex k; a closed loop drops the one row that Gauss-Bonnet makes
  // dependent (the hole's own row if the loop is a hole, else its last vertex).
  void add_chain_rows(int ci, const ChainSide& side, bool closed, const std::vector<double>& left_angle) {
    const size_t n = side.halfedges.size();
    const int hole = closed ? hole_loop_of(side) : -1;
    if (hole >= 0) out_[side.island].hole_replaced[hole] = 1;
    const size_t first = closed ? 0 : 1, last = closed ? (hole >= 0 ? n : n - 1) : n;
    for (size_t k = first; k < last; ++k) {
      const Halfedge h_in = side.halfedges[(k + n - 1) % n], h_out = side.halfedges[k % n];
      add_vertex_angle_row(ci, side.island, h_in, h_out, left_angle[k]);
    }
  }

  // Index of the hole loop this closed side runs along, or -1.
  int hole_loop_of(const ChainSide& side) const {
    const TriMesh& mesh = islands_[side.island].mesh;
    int loop = -1;
    for (Halfedge h : side.halfedges) {
      Halfedge b = mesh.is_boundary(h) ? h : mesh.opposite_halfedge_handle(h);
      if (!mesh.is_boundary(b)) return -1;
      const int l = loop_of_halfedge_.at({side.island, b.idx()});
      if (loop >= 0 && l != loop) return -1;
      loop = l;
    }
    return loop == prepared_[side.island].topology.outer_loop ? -1 : loop;
  }

  void add_group(int island, EdgeGroup group) { out_[island].groups.push_back(std::move(group)); }

  void lower_line(int ci, const Constraint& c) {
    for (const ChainSide& side : sides_[ci]) {
      add_chain_rows(ci, side, false, std::vector<double>(c.vertices.size(), M_PI));
      EdgeGroup g{side.halfedges, std::vector<double>(side.halfedges.size(), 1.0), true, ci};
      add_group(side.island, std::move(g));
      if (c.axis) add_axis(ci, side.island, side.halfedges.front(), c.axis, c.sense);
    }
  }

  // Without a sense on both lines, the row holds modulo pi and takes the
  // nearest turn along a path of faces: a line that curves in 3D (an arc
  // of cheese's holes) may then run back along a parallel one, crushing
  // the strip of faces between them.
  void add_axis(int ci, int island, Halfedge h, char axis, int sense) {
    auto& axes = out_[island].axes;
    if (!axes.empty()) {  // relative to the first axis edge: parallel or perpendicular
      const AxisEdge& first = axes.front();
      const double target = axis_angle(axis, sense) - axis_angle(first.axis, first.sense);
      add_path_row(ci, island, first.halfedge, h, target, axis_period(first.sense && sense));
    }
    axes.push_back({h, axis, sense, ci});
  }

  std::vector<double> edge_lengths(int island, const std::vector<Halfedge>& hs) const {
    std::vector<double> l;
    for (Halfedge h : hs) l.push_back(islands_[island].mesh.calc_edge_length(h));
    return l;
  }

  void lower_circle(int ci) {
    for (const ChainSide& side : sides_[ci]) {
      const std::vector<double> lengths = edge_lengths(side.island, side.halfedges);
      CyclicPolygon polygon;
      try {
        polygon = cyclic_polygon(lengths);
      } catch (const InputError& e) {
        fail(ci, e.what());
      }
      const bool inside_left = left_is_inside(side);
      std::vector<double> chord = lengths;  // each side's UV length, up to the common scale
      if (space_around_fixed_angles(side, inside_left, polygon)) {
        for (size_t k = 0; k < chord.size(); ++k) chord[k] = 2 * polygon.radius * std::sin(polygon.arcs[k] / 2);
      }
      // interior[k] is the angle at vertex k between sides k-1 and k, inside the circle.
      const std::vector<double> interior = inscribed_angles(polygon.arcs);
      std::vector<double> left(interior.size());
      for (size_t k = 0; k < interior.size(); ++k) left[k] = inside_left ? interior[k] : kTwoPi - interior[k];
      add_chain_rows(ci, side, true, left);
      std::vector<Halfedge> hs(side.halfedges.begin(), side.halfedges.end() - 1);  // closing edge follows
      std::vector<double> factor(hs.size());
      for (size_t k = 0; k < hs.size(); ++k) factor[k] = chord[k] / lengths[k];
      EdgeGroup g{hs, factor, false, ci};
      g.implied_squared_length = std::pow(chord.back(), 2);
      add_group(side.island, std::move(g));
    }
  }

  // A circle through a vertex where a single triangle holds both of its
  // edges, on either side, must take that triangle's angle there: step 1
  // turns the triangle as a whole. Its vertices are then spaced anew along
  // the same circle (arcs_with_fixed_angles), so that it still holds
  // exactly: the rim of a hole whose cap is a fan of triangles has two
  // such vertices, and float32 positions leave their angles 1e-5 rad off
  // the even spacing. Returns whether the arcs changed; if no spacing can
  // give those angles, the arcs stay, and the rows' check names the vertex.
  bool space_around_fixed_angles(const ChainSide& side, bool inside_left, CyclicPolygon& polygon) const {
    const size_t n = side.halfedges.size();
    std::vector<std::optional<double>> fixed(n);
    bool any = false;
    for (size_t k = 0; k < n; ++k) {
      const std::optional<double> left =
          fixed_left_angle(side.island, side.halfedges[(k + n - 1) % n], side.halfedges[k]);
      if (left) fixed[k] = inside_left ? *left : kTwoPi - *left;
      any = any || left.has_value();
    }
    if (!any) return false;
    std::vector<double> arcs = arcs_with_fixed_angles(polygon.arcs, fixed);
    if (arcs.empty()) return false;
    polygon.arcs = std::move(arcs);
    return true;
  }

  // The UV angle on the chain's left between h_in (a->v) and h_out (v->b)
  // where no rotation can change it: a single triangle holds both edges on
  // the left, or on the right (around an inner vertex the UV angles add up
  // to 2 pi; where the left leaves the surface the row is the right's).
  std::optional<double> fixed_left_angle(int island, Halfedge h_in, Halfedge h_out) const {
    const TriMesh& mesh = islands_[island].mesh;
    const LocalFrames& frames = prepared_[island].frames;
    const Halfedge back = mesh.opposite_halfedge_handle(h_in);
    const ArcWalk left = walk_arc(mesh, frames, h_out, back);
    if (left.complete && left.faces == 1) return left.angle_sum;
    const ArcWalk right = walk_arc(mesh, frames, back, h_out);
    if (right.complete && right.faces == 1) return kTwoPi - right.angle_sum;
    return std::nullopt;
  }

  // Whether the disk the closed side bounds (the side away from the outer
  // boundary; for a hole loop, the hole) is on the side's left.
  bool left_is_inside(const ChainSide& side) const {
    const TriMesh& mesh = islands_[side.island].mesh;
    const Topology& topo = prepared_[side.island].topology;
    bool left_empty = true, right_empty = true;
    for (Halfedge h : side.halfedges) {
      left_empty = left_empty && mesh.is_boundary(h);
      right_empty = right_empty && mesh.is_boundary(mesh.opposite_halfedge_handle(h));
    }
    if (left_empty || right_empty) {
      const Halfedge b = left_empty ? side.halfedges[0] : mesh.opposite_halfedge_handle(side.halfedges[0]);
      const bool outer = loop_of_halfedge_.at({side.island, b.idx()}) == topo.outer_loop;
      // along the outer loop the surface is inside; along a hole the hole is
      return left_empty ? !outer : outer;
    }
    // flood the faces on the left without crossing the loop
    std::vector<char> on_loop(mesh.n_edges(), 0), seen(mesh.n_faces(), 0);
    for (Halfedge h : side.halfedges) on_loop[mesh.edge_handle(h).idx()] = 1;
    std::vector<char> outer_edge(mesh.n_edges(), 0);
    for (Halfedge h : topo.loops[topo.outer_loop]) outer_edge[mesh.edge_handle(h).idx()] = 1;
    std::queue<TriMesh::FaceHandle> queue;
    for (Halfedge h : side.halfedges)
      if (!mesh.is_boundary(h) && !seen[mesh.face_handle(h).idx()]) {
        seen[mesh.face_handle(h).idx()] = 1;
        queue.push(mesh.face_handle(h));
      }
    while (!queue.empty()) {
      const auto f = queue.front();
      queue.pop();
      for (Halfedge h : mesh.fh_range(f)) {
        const int e = mesh.edge_handle(h).idx();
        if (outer_edge[e] && !on_loop[e]) return false;
        const Halfedge o = mesh.opposite_halfedge_handle(h);
        if (on_loop[e] || mesh.is_boundary(o) || seen[mesh.face_handle(o).idx()]) continue;
        seen[mesh.face_handle(o).idx()] = 1;
        queue.push(mesh.face_handle(o));
      }
    }
    return true;
  }

  void lower_shape(int ci, const Constraint& c) {
    for (const ChainSide& side : sides_[ci]) {
      const TriMesh& mesh = islands_[side.island].mesh;
      std::vector<Eigen::Vector2d> q = shape_outline(mesh, side, c.closed);
      std::vector<double> left = left_angles(q, c.closed);
      if (c.closed) check_closed_shape(ci, side, q, left);
      add_chain_rows(ci, side, c.closed, left);
      const size_t n = q.size();
      EdgeGroup g;
      g.owner = ci;
      const size_t edges = side.halfedges.size() - (c.closed ? 1 : 0);
      for (size_t k = 0; k < edges; ++k) {
        g.halfedges.push_back(side.halfedges[k]);
        g.factor.push_back((q[(k + 1) % n] - q[k]).norm() / mesh.calc_edge_length(side.halfedges[k]));
      }
      if (c.closed) g.implied_squared_length = (q[0] - q[n - 1]).squaredNorm();  // (its closing edge)
      add_group(side.island, std::move(g));
    }
  }

  // A closed shape around a disk of the surface: in a map without flipped
  // faces its outline turns once, counter-clockwise with the disk on its
  // left. One that turns the other way is the mirror image the plane's
  // normal gave (the surface along the chain can face either way of a plane
  // across it): mirrored. One that turns otherwise (an outline crossing
  // itself) cannot be kept: as a closed shape, lion's loop 24 of the
  // benchmark set left 40 faces flipped after 2.5 s.
  void check_closed_shape(int ci, const ChainSide& side, std::vector<Eigen::Vector2d>& q,
                          std::vector<double>& left) const {
    const bool inside_left = left_is_inside(side);
    if (!bounds_a_disk(side, inside_left)) return;
    const int turns = turning_number(left) * (inside_left ? 1 : -1);
    if (turns == -1) {
      for (Eigen::Vector2d& x : q) x.y() = -x.y();
      left = left_angles(q, true);
    } else if (turns != 1) {
      fail(ci, "its outline, projected onto its best-fit plane, crosses itself (it turns " +
                   std::to_string(turns) + " times around the part of the surface it encloses), so "
                   "no map without flipped faces keeps it; mark it as a circle, or keep the shape of a part of it");
    }
  }

  // Whether the faces on the enclosed side of a closed side (flooded without
  // crossing it) reach no other boundary and make a disk (V - E + F = 1).
  bool bounds_a_disk(const ChainSide& side, bool inside_left) const {
    const TriMesh& mesh = islands_[side.island].mesh;
    std::vector<char> on_loop(mesh.n_edges(), 0), face_in(mesh.n_faces(), 0);
    for (Halfedge h : side.halfedges) on_loop[mesh.edge_handle(h).idx()] = 1;
    std::vector<TriMesh::FaceHandle> region;
    for (Halfedge h : side.halfedges) {
      const Halfedge in = inside_left ? h : mesh.opposite_halfedge_handle(h);
      if (mesh.is_boundary(in)) return false;  // (a hole, or the outer boundary: no disk of faces)
      const auto f = mesh.face_handle(in);
      if (!face_in[f.idx()]) face_in[f.idx()] = 1, region.push_back(f);
    }
    for (size_t k = 0; k < region.size(); ++k)
      for (Halfedge h : mesh.fh_range(region[k])) {
        if (on_loop[mesh.edge_handle(h).idx()]) continue;
        const Halfedge o = mesh.opposite_halfedge_handle(h);
        if (mesh.is_boundary(o)) return false;
        const auto f = mesh.face_handle(o);
        if (!face_in[f.idx()]) face_in[f.idx()] = 1, region.push_back(f);
      }
    std::vector<char> vertex_in(mesh.n_vertices(), 0), edge_in(mesh.n_edges(), 0);
    long vertices = 0, edges = 0;
    for (const auto f : region)
      for (Halfedge h : mesh.fh_range(f)) {
        const int v = mesh.to_vertex_handle(h).idx(), e = mesh.edge_handle(h).idx();
        if (!vertex_in[v]) vertex_in[v] = 1, ++vertices;
        if (!edge_in[e]) edge_in[e] = 1, ++edges;
      }
    return vertices - edges + static_cast<long>(region.size()) == 1;
  }

  void lower_angle(int ci, const Constraint& c) {
    const auto [island, h1] = angle_edges_[ci][0];
    const Halfedge h2 = angle_edges_[ci][1].second;
    note_angle_at_vertex(ci, island, h1, h2, c.degrees);
    add_path_row(ci, island, h1, h2, c.degrees * M_PI / 180, kTwoPi);
    for (Halfedge h : {h1, h2}) add_group(island, EdgeGroup{{h}, {1.0}, true, ci});
  }

  // An angle between two edges at a shared inner vertex, for the check that
  // no two edges leave it in one direction (angle_folds.h).
  void note_angle_at_vertex(int ci, int island, Halfedge h1, Halfedge h2, double degrees) {
    const TriMesh& mesh = islands_[island].mesh;
    if (mesh.edge_handle(h1) == mesh.edge_handle(h2)) return;
    for (auto v : {mesh.from_vertex_handle(h1), mesh.to_vertex_handle(h1)})
      for (auto w : {mesh.from_vertex_handle(h2), mesh.to_vertex_handle(h2)}) {
        if (v != w || mesh.is_boundary(v)) continue;
        // each edge as the halfedge leaving v, turned half round if it comes in
        const bool in1 = v == mesh.to_vertex_handle(h1), in2 = v == mesh.to_vertex_handle(h2);
        const Halfedge out1 = in1 ? mesh.opposite_halfedge_handle(h1) : h1;
        const Halfedge out2 = in2 ? mesh.opposite_halfedge_handle(h2) : h2;
        angles_at_vertices_.push_back({ci, island, v.idx(), out1.idx(), out2.idx(),
                                       degrees + (in2 ? 180.0 : 0.0) - (in1 ? 180.0 : 0.0)});
      }
  }

  void check_angle_folds() const {
    const std::optional<AngleFold> fold = find_angle_fold(angles_at_vertices_);
    if (!fold) return;
    const std::string vertex = std::to_string(source(fold->island, TriMesh::VertexHandle(fold->vertex)));
    if (fold->owners.size() == 1)
      fail(fold->owners.front(), "its two edges would leave vertex " + vertex +
                                     " in the same direction, folding the faces between them");
    throw InputError("constraints " + index_list(fold->owners) + ": together they would have two edges leave vertex " + vertex +
                     " in the same direction, folding the faces between them");
  }

  // Row: the UV direction of h2 minus that of h1 = target (mod modulus),
  // through a dual path of faces (breadth first, around fixed edges if it can).
  void add_path_row(int ci, int island, Halfedge h1, Halfedge h2, double target, double modulus) {
    const TriMesh& mesh = islands_[island].mesh;
    const LocalFrames& frames = prepared_[island].frames;
    const auto [f1, phi1] = local_direction(mesh, frames, h1);
    const auto [f2, phi2] = local_direction(mesh, frames, h2);
    std::vector<Halfedge> path = dual_path(island, f1, f2, true);
    if (path.empty() && f1 != f2) path = dual_path(island, f1, f2, false);
    AngleRow row;
    row.owner = ci;
    row.owner_name = name(ci);
    row.modulus = modulus;
    row.crossed = path;
    row.target = target;
    double unfold = 0;
    for (Halfedge x : path) unfold += unfolding_rotation(mesh, frames, x);
    row.fixed_angle = phi2 - phi1 + unfold;
    row.where = f1 == f2 ? "between two edges of the single triangle " +
                               std::to_string(islands_[island].triangles[f1.idx()])
                         : "between its edges";
    out_[island].rows.push_back(std::move(row));
  }

  // Crossings (each halfedge in the face being left) from f1 to f2.
  std::vector<Halfedge> dual_path(int island, TriMesh::FaceHandle f1, TriMesh::FaceHandle f2,
                                  bool avoid_fixed) const {
    const TriMesh& mesh = islands_[island].mesh;
    const auto& fixed = out_[island].zero_edge;
    std::vector<Halfedge> via(mesh.n_faces());
    std::vector<char> seen(mesh.n_faces(), 0);
    std::queue<TriMesh::FaceHandle> queue;
    queue.push(f1);
    seen[f1.idx()] = 1;
    while (!queue.empty() && !seen[f2.idx()]) {
      const auto f = queue.front();
      queue.pop();
      for (Halfedge h : mesh.fh_range(f)) {
        const Halfedge o = mesh.opposite_halfedge_handle(h);
        if (mesh.is_boundary(o) || (avoid_fixed && fixed[mesh.edge_handle(h).idx()] >= 0)) continue;
        const auto g = mesh.face_handle(o);
        if (seen[g.idx()]) continue;
        seen[g.idx()] = 1;
        via[g.idx()] = h;
        queue.push(g);
      }
    }
    std::vector<Halfedge> path;
    if (!seen[f2.idx()]) return path;
    for (auto f = f2; f != f1; f = mesh.face_handle(via[f.idx()])) path.push_back(via[f.idx()]);
    return {path.rbegin(), path.rend()};
  }

  void lower_region(int ci) {
    const int island = region_island_[ci];
    const TriMesh& mesh = islands_[island].mesh;
    const LocalFrames& frames = prepared_[island].frames;
    const std::vector<char>& in_region = region_faces_[ci];
    // Developable: every vertex surrounded by region faces is flat.
    for (auto v : mesh.vertices()) {
      if (mesh.is_boundary(v)) continue;
      bool inside = true;
      for (auto f : mesh.vf_range(v)) inside = inside && in_region[f.idx()];
      if (!inside) continue;
      const double defect = kTwoPi - walk_arc(mesh, frames, mesh.halfedge_handle(v), Halfedge()).angle_sum;
      if (std::abs(defect) > 1e-8) {
        fail(ci, "the region is not developable: vertex " + std::to_string(source(island, v)) +
                     " has angle defect " + std::to_string(defect) + " rad, so it cannot keep its shape");
      }
    }
    // A spanning forest of the region's edges keeps the equations independent.
    UnionFind forest(static_cast<int>(mesh.n_vertices()));
    EdgeGroup g;
    g.owner = ci;
    std::vector<char> seen(mesh.n_edges(), 0);
    for (auto f : mesh.faces()) {
      if (!in_region[f.idx()]) continue;
      for (Halfedge h : mesh.fh_range(f)) {
        if (seen[mesh.edge_handle(h).idx()]++) continue;
        const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
        if (forest.find(a) == forest.find(b)) {
          g.implied_squared_length += std::pow(mesh.calc_edge_length(h), 2);
          continue;
        }
        forest.unite(a, b);
        g.halfedges.push_back(h);
        g.factor.push_back(1.0);
      }
    }
    add_group(island, std::move(g));
  }

  void lower_pin(int ci, const Constraint& c) {
    const auto [it, fresh] = pin_of_vertex_.emplace(c.vertex, ci);
    if (!fresh && input_.constraints[it->second].uv != c.uv) {
      throw InputError("constraints " + std::to_string(it->second) + ", " + std::to_string(ci) +
                       ": vertex " + std::to_string(c.vertex) + " is pinned to two different places");
    }
    if (!fresh) return;  // the same pin twice
    bool found = false;
    for (const Island& island : islands_)
      for (size_t v = 0; v < island.source_vertex.size(); ++v)
        if (island.source_vertex[v] == c.vertex) {
          out_[island.index].pins.push_back({int(v), c.uv / prepared_[island.index].scale, ci});
          found = true;
        }
    if (!found) fail(ci, "vertex " + std::to_string(c.vertex) + " belongs to no face");
  }

  const MeshInput& input_;
  const std::vector<Island>& islands_;
  const std::vector<PreparedIsland>& prepared_;
  EdgeIndex index_;
  std::vector<IslandConstraints> out_;
  std::map<std::pair<int, int>, int> loop_of_halfedge_;  // (island, boundary halfedge) -> loop
  std::vector<std::vector<ChainSide>> sides_;
  std::map<int, std::vector<std::pair<int, Halfedge>>> angle_edges_;
  std::vector<AngleAtVertex> angles_at_vertices_;
  std::map<int, std::vector<char>> region_faces_;
  std::map<int, int> region_island_;
  std::map<int, int> pin_of_vertex_;  // input vertex -> its first pin constraint
};

}  // namespace

std::vector<IslandConstraints> lower_constraints(const MeshInput& input,
                                                 const std::vector<Island>& islands,
                                                 const std::vector<PreparedIsland>& prepared) {
  return Lowering(input, islands, prepared).run();
}

double uv_direction(const TriMesh& mesh, const LocalFrames& frames,
                    const std::vector<double>& theta, TriMesh::HalfedgeHandle h) {
  const auto [f, phi] = local_direction(mesh, frames, h);
  return theta[f.idx()] + phi;
}

}  // namespace cuv
