#include "cuv/cyclic_polygon.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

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

std::vector<double> cyclic_polygon_angles(const std::vector<double>& sides) {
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
  const double R = centre_inside
                       ? bisect([&](double r) { return sum_except(r, -1) - 2 * M_PI; }, longest / 2, hi)
                       : bisect([&](double r) { return central(m, r) - sum_except(r, m); }, longest / 2, hi);

  std::vector<double> a(n), angle(n);
  for (int i = 0; i < n; ++i) a[i] = central(i, R);
  for (int i = 0; i < n; ++i) {
    const int prev = (i + n - 1) % n;
    angle[i] = M_PI - (a[prev] + a[i]) / 2;
  }
  if (!centre_inside) {  // the two ends of the longest side
    angle[m] = (a[m] - a[(m + 1) % n]) / 2;
    angle[(m + 1) % n] = (a[m] - a[(m + n - 1) % n]) / 2;
  }
  return angle;
}

}  // namespace cuv
