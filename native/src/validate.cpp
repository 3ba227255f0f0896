#include "cuv/validate.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <queue>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cuv/errors.h"

namespace cuv {
namespace {

// Every error names at most this many elements, then says how many there are.
constexpr size_t kNamed = 10;
// Supported coordinate magnitude and smallest supported face: squared
// lengths must stay far from overflow and underflow in double precision.
constexpr double kMaxCoordinate = 1e100;
constexpr double kMinFaceSize = 1e-100;
// A face is degenerate when twice its area is below this times its longest
// edge squared (a needle of relative height 1e-14, or collinear corners).
constexpr double kMinRelativeArea = 1e-14;

std::string str(long long i) { return std::to_string(i); }

// "3, 5, 9", or "0, 1, ..., 9 and 15 more" when there are more than kNamed.
std::string join_named(const std::vector<std::string>& first, size_t total) {
  std::string out;
  for (size_t i = 0; i < first.size() && i < kNamed; ++i) out += (i ? ", " : "") + first[i];
  if (total > kNamed) out += " and " + str(static_cast<long long>(total - kNamed)) + " more";
  return out;
}

std::string name_list(const std::vector<std::string>& items) { return join_named(items, items.size()); }

std::string name_list(const std::vector<int>& items) {
  std::vector<std::string> first;
  for (size_t i = 0; i < items.size() && i < kNamed; ++i) first.push_back(str(items[i]));
  return join_named(first, items.size());
}

std::string edge_name(int a, int b) { return "edge (" + str(std::min(a, b)) + ", " + str(std::max(a, b)) + ")"; }

void check_indices(const MatX3i& F, int n) {
  std::vector<std::string> bad;
  size_t count = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (v < 0 || v >= n) {
        if (++count <= kNamed) bad.push_back("face " + str(f) + " uses vertex " + str(v));
        break;
      }
    }
  }
  if (count == 0) return;
  const std::string range = n > 0 ? ", out of range 0.." + str(n - 1) : ", but the mesh has no vertices";
  if (count == 1) throw InputError(bad[0] + range);
  throw InputError(str(static_cast<long long>(count)) + " faces use vertices out of range (the mesh has " +
                   str(n) + " vertices): " + join_named(bad, count));
}

void check_repeats(const MatX3i& F) {
  std::vector<std::pair<int, int>> bad;  // face, repeated vertex
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || a == c) bad.push_back({static_cast<int>(f), a});
    else if (b == c) bad.push_back({static_cast<int>(f), b});
  }
  if (bad.empty()) return;
  if (bad.size() == 1) throw InputError("face " + str(bad[0].first) + " repeats vertex " + str(bad[0].second));
  std::vector<std::string> named;
  for (size_t i = 0; i < bad.size() && i < kNamed; ++i)
    named.push_back(str(bad[i].first) + " (vertex " + str(bad[i].second) + ")");
  throw InputError(str(static_cast<long long>(bad.size())) + " faces repeat a vertex: " +
                   join_named(named, bad.size()));
}

// Only vertices that a face uses: loose vertices are ignored like loose edges.
void check_vertices(const MatX3d& V, const MatX3i& F) {
  std::vector<char> used(static_cast<size_t>(V.rows()), 0);
  for (Eigen::Index i = 0; i < F.size(); ++i) used[static_cast<size_t>(F.data()[i])] = 1;
  std::vector<int> non_finite, huge;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (!used[static_cast<size_t>(i)]) continue;
    if (!V.row(i).allFinite()) non_finite.push_back(static_cast<int>(i));
    else if (V.row(i).cwiseAbs().maxCoeff() > kMaxCoordinate) huge.push_back(static_cast<int>(i));
  }
  if (non_finite.size() == 1) throw InputError("vertex " + str(non_finite[0]) + " has a non-finite coordinate");
  if (!non_finite.empty()) {
    throw InputError(str(static_cast<long long>(non_finite.size())) +
                     " vertices have non-finite coordinates: " + name_list(non_finite));
  }
  if (!huge.empty()) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", kMaxCoordinate);
    throw InputError((huge.size() == 1 ? "vertex " + str(huge[0]) + " has a coordinate"
                                       : str(static_cast<long long>(huge.size())) + " vertices have coordinates") +
                     " larger than " + limit + " in magnitude" +
                     (huge.size() == 1 ? std::string() : ": " + name_list(huge)) +
                     "; scale the mesh down");
  }
}

// Degenerate faces, relative to each face's own size so the test does not
// depend on the mesh's scale; computed on the face scaled to unit size so it
// neither overflows nor underflows.
void check_areas(const MatX3d& V, const MatX3i& F) {
  std::vector<int> degenerate, tiny;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double size = std::max({(b - a).cwiseAbs().maxCoeff(), (c - b).cwiseAbs().maxCoeff(),
                                  (a - c).cwiseAbs().maxCoeff()});
    if (!(size >= kMinFaceSize)) {
      (size > 0 ? tiny : degenerate).push_back(static_cast<int>(f));
      continue;
    }
    const Eigen::Vector3d u = (b - a) / size, v = (c - a) / size, w = (c - b) / size;
    const double twice_area = u.cross(v).norm();
    const double longest2 = std::max({u.squaredNorm(), v.squaredNorm(), w.squaredNorm()});
    if (!(twice_area > kMinRelativeArea * longest2)) degenerate.push_back(static_cast<int>(f));
  }
  if (!degenerate.empty()) {
    throw InputError(str(static_cast<long long>(degenerate.size())) +
                     " face(s) have zero area (collinear or coincident corners): " + name_list(degenerate) +
                     "; remove them or merge their vertices");
  }
  if (!tiny.empty()) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", kMinFaceSize);
    throw InputError(str(static_cast<long long>(tiny.size())) + " face(s) are smaller than " + limit +
                     " (scale the mesh up): " + name_list(tiny));
  }
}

std::string edge_name(uint64_t key) {
  return "edge (" + str(static_cast<long long>(key >> 32)) + ", " +
         str(static_cast<long long>(key & 0xffffffffu)) + ")";
}

void check_seams(const EdgeTable& edges, const MatX2i& seams, int n) {
  for (Eigen::Index s = 0; s < seams.rows(); ++s) {
    const int a = seams(s, 0), b = seams(s, 1);
    const std::string name = "seam " + str(s) + " (" + str(a) + ", " + str(b) + ")";
    if (a < 0 || b < 0 || a >= n || b >= n) throw InputError(name + " uses a vertex out of range");
    if (a == b || !edges.contains(edge_key(a, b))) throw InputError(name + " is not an edge of the mesh");
  }
}

// Two faces on the same three vertices (same or reversed order): both use
// the edge between their two smallest vertices, so the uses of each edge
// that is its face's two smallest are compared by the face's third vertex.
void check_duplicates(const MatX3i& F, const EdgeTable& edges) {
  std::vector<std::string> pairs;
  std::vector<std::pair<int, int>> third_and_face;
  for (const auto& [begin, end] : edges.groups()) {
    if (end - begin < 2) continue;
    third_and_face.clear();
    for (size_t i = begin; i < end; ++i) {
      const EdgeUse& use = edges.uses()[i];
      const int third = F(use.face, (use.corner + 2) % 3);
      if (third > static_cast<int>(use.key & 0xffffffffu)) third_and_face.push_back({third, use.face});
    }
    std::sort(third_and_face.begin(), third_and_face.end());
    for (size_t i = 1; i < third_and_face.size(); ++i)
      if (third_and_face[i].first == third_and_face[i - 1].first)
        pairs.push_back(str(third_and_face[i - 1].second) + " and " + str(third_and_face[i].second));
  }
  if (pairs.empty()) return;
  std::sort(pairs.begin(), pairs.end());
  if (pairs.size() == 1) throw InputError("faces " + pairs[0] + " use the same three vertices (a duplicate face); delete one");
  throw InputError(str(static_cast<long long>(pairs.size())) +
                   " pairs of faces use the same three vertices (duplicate faces): " + name_list(pairs));
}

void check_manifold(const EdgeTable& edges) {
  std::vector<std::string> bad;
  size_t count = 0;
  std::string first;
  for (const auto& [begin, end] : edges.groups()) {
    if (end - begin <= 2) continue;
    const uint64_t key = edges.uses()[begin].key;
    if (first.empty()) {
      std::string faces;
      for (size_t i = begin; i < end; ++i) faces += (i > begin ? ", " : "") + str(edges.uses()[i].face);
      first = "non-manifold " + edge_name(key) + " is shared by " + str(static_cast<long long>(end - begin)) +
              " faces: " + faces;
    }
    if (++count <= kNamed) bad.push_back(edge_name(key).substr(5));  // "(a, b)"
  }
  if (count == 0) return;
  if (count == 1) throw InputError(first);
  throw InputError(first + "; " + str(static_cast<long long>(count)) +
                   " edges are shared by more than two faces: " + join_named(bad, count));
}

// Orientation, part by part (faces joined across non-seam edges): a face must
// walk every such edge opposite to its neighbour. A part that can be fixed by
// flipping faces gets the list of faces to flip (the smaller class); one that
// cannot (a Moebius band) must be cut by a seam.
void check_orientation(const MatX3i& F, const EdgeTable& edges, const std::vector<uint64_t>& seam_keys) {
  // Every joined pair walking its edge both ways is the usual case: then
  // each part is oriented and none is a Moebius band (one would need a
  // pair that disagrees), and the walk over the parts below is not needed.
  bool all_agree = true;
  for (const auto& [begin, end] : edges.groups())
    if (end - begin == 2 && edges.uses()[begin].forward == edges.uses()[begin + 1].forward &&
        !std::binary_search(seam_keys.begin(), seam_keys.end(), edges.uses()[begin].key)) {
      all_agree = false;
      break;
    }
  if (all_agree) return;
  const int m = static_cast<int>(F.rows());
  std::vector<int> across(static_cast<size_t>(3 * m), -1);  // corner slot -> neighbour slot
  std::vector<char> consistent(static_cast<size_t>(3 * m), 1);
  for (const auto& [begin, end] : edges.groups()) {
    if (end - begin != 2) continue;
    const EdgeUse& x = edges.uses()[begin];
    const EdgeUse& y = edges.uses()[begin + 1];
    if (std::binary_search(seam_keys.begin(), seam_keys.end(), x.key)) continue;
    across[3 * x.face + x.corner] = 3 * y.face + y.corner;
    across[3 * y.face + y.corner] = 3 * x.face + x.corner;
    consistent[3 * x.face + x.corner] = consistent[3 * y.face + y.corner] = x.forward != y.forward;
  }
  std::vector<signed char> flip(static_cast<size_t>(m), -1);
  for (int root = 0; root < m; ++root) {
    if (flip[root] >= 0) continue;
    std::vector<int> part{root};
    flip[root] = 0;
    int bad_slot = -1;  // first edge (as a slot of the earlier face) where orientations disagree
    for (size_t q = 0; q < part.size(); ++q) {
      const int f = part[q];
      for (int k = 0; k < 3; ++k) {
        const int slot = 3 * f + k, other = across[slot];
        if (other < 0) continue;
        const int g = other / 3;
        const signed char want = static_cast<signed char>(flip[f] ^ (consistent[slot] ? 0 : 1));
        if (!consistent[slot] && bad_slot < 0) bad_slot = slot;
        if (flip[g] < 0) {
          flip[g] = want;
          part.push_back(g);
        } else if (flip[g] != want) {
          const int a = F(f, k), b = F(f, (k + 1) % 3);
          throw InputError("faces " + str(std::min(f, g)) + " and " + str(std::max(f, g)) +
                           " cannot be oriented consistently across " + edge_name(a, b) +
                           ": the surface around them is non-orientable (a Moebius band); mark a seam "
                           "that cuts across it");
        }
      }
    }
    if (bad_slot < 0) continue;
    std::vector<int> ones, zeros;
    for (int f : part) (flip[f] ? ones : zeros).push_back(f);
    std::vector<int>& to_flip = ones.size() <= zeros.size() ? ones : zeros;
    std::sort(to_flip.begin(), to_flip.end());
    const int f = bad_slot / 3, g = across[bad_slot] / 3, k = bad_slot % 3;
    std::string what = "faces " + str(std::min(f, g)) + " and " + str(std::max(f, g)) +
                       " are oriented inconsistently across " + edge_name(F(f, k), F(f, (k + 1) % 3)) + "; flip ";
    what += to_flip.size() == 1 ? "face " + str(to_flip[0])
                                : str(static_cast<long long>(to_flip.size())) + " of the " +
                                      str(static_cast<long long>(part.size())) + " faces in their part: " +
                                      name_list(to_flip);
    throw InputError(what + " (recalculate normals)");
  }
}

}  // namespace

void check_island_areas(const Island& island, const LocalFrames& frames, double extent) {
  std::vector<int> lost;
  for (size_t f = 0; f < frames.corner.size(); ++f) {
    const auto& c = frames.corner[f];
    const double longest2 = std::max({(c[1] - c[0]).squaredNorm(), (c[2] - c[0]).squaredNorm(),
                                      (c[2] - c[1]).squaredNorm()});
    if (!(2 * frames.area[f] > kMinRelativeArea * longest2)) lost.push_back(island.triangles[f]);
  }
  if (lost.empty()) return;
  char across[32];
  std::snprintf(across, sizeof across, "%g", extent);
  throw InputError(str(static_cast<long long>(lost.size())) + " face(s) are too small for their island (" +
                   std::string(across) + " units across) to keep an area in double precision: " +
                   name_list(lost) + "; merge their vertices, or cut the island smaller with seams");
}

EdgeTable validate_input(const MeshInput& input) {
  const MatX3i& F = input.triangles;
  const int n = static_cast<int>(input.vertices.rows());
  if (F.rows() == 0) throw InputError("the mesh has no faces");
  check_indices(F, n);
  check_repeats(F);
  check_vertices(input.vertices, F);
  check_areas(input.vertices, F);
  EdgeTable edges(F);
  check_seams(edges, input.seams, n);
  check_duplicates(F, edges);
  check_manifold(edges);
  check_orientation(F, edges, seam_keys(input.seams));
  return edges;
}

}  // namespace cuv
