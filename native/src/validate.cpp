#include "cuv/validate.h"

#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "cuv/edge_key.h"
#include <Eigen/Geometry>

#include "cuv/errors.h"

namespace cuv {
namespace {

void check_vertices(const MatX3d& V) {
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (!V.row(i).allFinite()) {
      throw InputError("vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

void check_faces(const MatX3d& V, const MatX3i& F) {
  const int n = static_cast<int>(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (v < 0 || v >= n) {
        throw InputError("face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                         ", out of range 0.." + std::to_string(n - 1));
      }
    }
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0)) {
      throw InputError("face " + std::to_string(f) + " repeats a vertex");
    }
  }
}

// Zero area relative to the face's own size, so the test does not depend on
// the mesh's scale.
void check_areas(const MatX3d& V, const MatX3i& F) {
  std::vector<int> bad;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double twice_area = (b - a).cross(c - a).norm();
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!(twice_area > 1e-14 * longest2)) bad.push_back(static_cast<int>(f));
  }
  if (bad.empty()) return;
  std::string list;
  for (size_t i = 0; i < bad.size() && i < 5; ++i) list += (i ? ", " : "") + std::to_string(bad[i]);
  if (bad.size() > 5) list += ", ...";
  throw InputError(std::to_string(bad.size()) + " face(s) have zero area: " + list);
}

// Each undirected edge: the faces using it and the direction they walk it.
void check_edges(const MatX3i& F) {
  struct Use {
    int face = -1;
    bool forward = false;
  };
  std::unordered_map<EdgeKey, std::vector<Use>, EdgeKeyHash> uses;
  uses.reserve(F.rows() * 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      uses[EdgeKey(a, b)].push_back({static_cast<int>(f), a < b});
    }
  }
  for (const auto& [edge, list] : uses) {
    const std::string name =
        "edge (" + std::to_string(edge.a) + ", " + std::to_string(edge.b) + ")";
    if (list.size() > 2) {
      std::string faces;
      for (size_t i = 0; i < list.size(); ++i) faces += (i ? ", " : "") + std::to_string(list[i].face);
      throw InputError("non-manifold " + name + " is shared by " + std::to_string(list.size()) +
                       " faces: " + faces);
    }
    if (list.size() == 2 && list[0].forward == list[1].forward) {
      throw InputError("faces " + std::to_string(list[0].face) + " and " +
                       std::to_string(list[1].face) + " are oriented inconsistently across " +
                       name);
    }
  }
}

void check_seams(const MatX3i& F, const MatX2i& seams, int n) {
  std::unordered_map<EdgeKey, int, EdgeKeyHash> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges[EdgeKey(F(f, k), F(f, (k + 1) % 3))] = 1;
  for (Eigen::Index s = 0; s < seams.rows(); ++s) {
    const int a = seams(s, 0), b = seams(s, 1);
    const std::string name = "seam " + std::to_string(s) + " (" + std::to_string(a) + ", " +
                             std::to_string(b) + ")";
    if (a < 0 || b < 0 || a >= n || b >= n) throw InputError(name + " uses a vertex out of range");
    if (!edges.count(EdgeKey(a, b))) throw InputError(name + " is not an edge of the mesh");
  }
}

}  // namespace

void validate_input(const MeshInput& input) {
  if (input.triangles.rows() == 0) throw InputError("the mesh has no faces");
  check_vertices(input.vertices);
  check_faces(input.vertices, input.triangles);
  check_areas(input.vertices, input.triangles);
  check_edges(input.triangles);
  check_seams(input.triangles, input.seams, static_cast<int>(input.vertices.rows()));
}

}  // namespace cuv
