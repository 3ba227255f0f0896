#include "cuv/cyclic_polygon.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include <Eigen/Dense>

#include "cuv/errors.h"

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
  // and the arcs' sum 2 pi. The nearest a in the metric diag(1 / arcs) is
  // arcs + W B^T y with (B W B^T) y = c - B arcs, W = diag(arcs).
  const int n = static_cast<int>(arcs.size());
  std::vector<int> rows;
  for (int i = 0; i < n; ++i)
    if (fixed[i]) rows.push_back(i);
  const int k = static_cast<int>(rows.size()) + 1;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(k, n);
  Eigen::VectorXd c(k);
  for (int r = 0; r + 1 < k; ++r) {
    const int i = rows[r];
    B(r, (i + n - 1) % n) += 1;
    B(r, i) += 1;
    c(r) = 2 * M_PI - 2 * *fixed[i];
  }
  B.row(k - 1).setOnes();
  c(k - 1) = 2 * M_PI;
  const Eigen::VectorXd a0 = Eigen::Map<const Eigen::VectorXd>(arcs.data(), n);
  const Eigen::MatrixXd BW = B * a0.asDiagonal();
  // (all vertices fixed make the rows dependent: hence a rank-revealing solve)
  const Eigen::VectorXd y = (BW * B.transpose()).completeOrthogonalDecomposition().solve(c - B * a0);
  const Eigen::VectorXd a = a0 + BW.transpose() * y;
  if (!((B * a - c).cwiseAbs().maxCoeff() < 1e-9) || !(a.minCoeff() > 0)) return {};
  return std::vector<double>(a.data(), a.data() + n);
}

}  // namespace cuv
