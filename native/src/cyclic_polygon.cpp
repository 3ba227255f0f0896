#include "cuv/cyclic_polygon.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include <Eigen/SparseCore>

#include "cuv/errors.h"
#include "cuv/linalg/sparse_qr.h"

namespace cuv {
namespace {

// Root of a function that is positive at lo and negative at hi, to round-off.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-16 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

CyclicPolygon cyclic_polygon(const std::vector<double>& sides) {
  const int n = static_cast<int>(sides.size());
  const int m = static_cast<int>(std::max_element(sides.begin(), sides.end()) - sides.begin());
  const double longest = sides[m];
  const double others = std::accumulate(sides.begin(), sides.end(), 0.0) - longest;
  if (n < 3 || !(longest < others * (1 - 1e-12))) {
    throw InputError("no polygon has these side lengths (the longest is not shorter than the rest)");
  }
  auto central = [&](int i, double R) { return 2 * std::asin(std::min(1.0, sides[i] / (2 * R))); };
  auto sum_except = [&](double R, int skip) {
    double s = 0;
    for (int i = 0; i < n; ++i)
      if (i != skip) s += central(i, R);
    return s;
  };
  // The centre lies inside iff the sectors at the smallest radius cover the circle.
  const bool centre_inside = sum_except(longest / 2, -1) >= 2 * M_PI;
  // Upper bracket: a radius where the sectors certainly fit (sum a_i ~ perimeter / R).
  const double hi = 2 * (longest + others);
  CyclicPolygon out;
  out.radius = centre_inside
                   ? bisect([&](double r) { return sum_except(r, -1) - 2 * M_PI; }, longest / 2, hi)
                   : bisect([&](double r) { return central(m, r) - sum_except(r, m); }, longest / 2, hi);
  out.arcs.resize(n);
  for (int i = 0; i < n; ++i) out.arcs[i] = central(i, out.radius);
  if (!centre_inside) out.arcs[m] = 2 * M_PI - out.arcs[m];  // the longest side goes the long way round
  return out;
}

std::vector<double> inscribed_angles(const std::vector<double>& arcs) {
  const size_t n = arcs.size();
  std::vector<double> angle(n);
  for (size_t i = 0; i < n; ++i) angle[i] = M_PI - (arcs[(i + n - 1) % n] + arcs[i]) / 2;
  return angle;
}

std::vector<double> cyclic_polygon_angles(const std::vector<double>& sides) {
  return inscribed_angles(cyclic_polygon(sides).arcs);
}

std::vector<double> arcs_with_fixed_angles(const std::vector<double>& arcs,
                                           const std::vector<std::optional<double>>& fixed) {
  // Rows B a = c: a[i-1] + a[i] = 2 pi - 2 fixed[i] at each fixed vertex,
  // and the arcs' sum 2 pi. With a = arcs + W z, W = diag(sqrt(arcs)), the
  // nearest a in the metric diag(1 / arcs) is the least-norm z of
  // (B W) z = c - B arcs: SPQR's, sparse, and rank-revealing where every
  // vertex is fixed and the rows depend on each other.
  const int n = static_cast<int>(arcs.size());
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> rhs;
  const Eigen::VectorXd a0 = Eigen::Map<const Eigen::VectorXd>(arcs.data(), n);
  const Eigen::VectorXd w = a0.cwiseSqrt();
  for (int i = 0; i < n; ++i) {
    if (!fixed[i]) continue;
    const int r = static_cast<int>(rhs.size()), prev = (i + n - 1) % n;
    triplets.emplace_back(r, prev, w(prev));
    triplets.emplace_back(r, i, w(i));
    rhs.push_back(2 * M_PI - 2 * *fixed[i] - a0(prev) - a0(i));
  }
  const int sum_row = static_cast<int>(rhs.size());
  for (int i = 0; i < n; ++i) triplets.emplace_back(sum_row, i, w(i));
  rhs.push_back(2 * M_PI - a0.sum());
  Eigen::SparseMatrix<double> BW(sum_row + 1, n);
  BW.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(rhs.data(), sum_row + 1);
  const Eigen::VectorXd a = a0 + w.cwiseProduct(min_norm_solve(BW, c, "a circle's spacing"));
  if (!((BW * (a - a0).cwiseQuotient(w) - c).cwiseAbs().maxCoeff() < 1e-9) || !(a.minCoeff() > 0)) return {};
  return std::vector<double>(a.data(), a.data() + n);
}

}  // namespace cuv
