// libFuzzer harness: cuv::unwrap on meshes and constraints decoded from the
// fuzz input (FuzzedDataProvider). Half the meshes start as a small grid that
// is then damaged (vertices moved to extreme values, faces re-wound, dropped
// or added, seams and constraints along real edges), so that most inputs get
// past validation into the solver; the others are arbitrary triangle soups.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <limits>
#include <vector>

#include "fuzz_common.h"

namespace {

double palette(FuzzedDataProvider& in) {
  static const double kValues[] = {0,     1,      -1,    0.5,   1e-30, -1e-30, 1e-12, -1e-12, 1e7,
                                   -1e7,  1e12,   -1e12, 1e30,  -1e30, 1e150,  1e-150,
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity()};
  if (in.ConsumeBool()) return in.PickValueInArray(kValues);
  return in.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
}

int index(FuzzedDataProvider& in, int n) {
  if (n > 0 && in.ConsumeIntegralInRange<int>(0, 15) != 0) return in.ConsumeIntegralInRange<int>(0, n - 1);
  return in.ConsumeIntegralInRange<int>(-2, n + 2);  // sometimes out of range
}

cuv::MeshInput damaged_grid(FuzzedDataProvider& in) {
  const int n = in.ConsumeIntegralInRange<int>(1, 6);
  const double lift = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
  cuv::MeshInput m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  for (int r = 0; r <= n; ++r)
    for (int s = 0; s <= n; ++s) {
      const double x = double(s) / n, y = double(r) / n;
      m.vertices.row(r * (n + 1) + s) << x, y, lift * std::sin(3 * x) * std::cos(2 * y);
    }
  m.triangles.resize(2 * n * n, 3);
  for (int r = 0, t = 0; r < n; ++r)
    for (int s = 0; s < n; ++s) {
      const int a = r * (n + 1) + s;
      m.triangles.row(t++) << a, a + 1, a + n + 2;
      m.triangles.row(t++) << a, a + n + 2, a + n + 1;
    }
  const double scale = std::pow(10.0, in.ConsumeIntegralInRange<int>(-14, 14));
  m.vertices *= scale;
  const int damage = in.ConsumeIntegralInRange<int>(0, 4);
  for (int d = 0; d < damage && in.remaining_bytes() > 0; ++d) {
    switch (in.ConsumeIntegralInRange<int>(0, 5)) {
      case 0: {  // a coordinate to an extreme or non-finite value
        const int v = in.ConsumeIntegralInRange<int>(0, int(m.vertices.rows()) - 1), k = in.ConsumeIntegralInRange<int>(0, 2);
        m.vertices(v, k) = palette(in);
        break;
      }
      case 1: {  // re-wind a face
        const int t = in.ConsumeIntegralInRange<int>(0, int(m.triangles.rows()) - 1);
        std::swap(m.triangles(t, 1), m.triangles(t, 2));
        break;
      }
      case 2: m.triangles(in.ConsumeIntegralInRange<int>(0, int(m.triangles.rows()) - 1), in.ConsumeIntegralInRange<int>(0, 2)) = index(in, int(m.vertices.rows())); break;
      case 3: {  // one vertex onto another
        const int a = in.ConsumeIntegralInRange<int>(0, int(m.vertices.rows()) - 1), b = in.ConsumeIntegralInRange<int>(0, int(m.vertices.rows()) - 1);
        m.vertices.row(a) = m.vertices.row(b);
        break;
      }
      case 4: if (m.triangles.rows() > 1) m.triangles.conservativeResize(m.triangles.rows() - 1, 3); break;
      case 5: {  // an extra face
        m.triangles.conservativeResize(m.triangles.rows() + 1, 3);
        for (int k = 0; k < 3; ++k) m.triangles(m.triangles.rows() - 1, k) = index(in, int(m.vertices.rows()));
        break;
      }
    }
  }
  return m;
}

cuv::MeshInput soup(FuzzedDataProvider& in) {
  cuv::MeshInput m;
  const int nv = in.ConsumeIntegralInRange<int>(0, 24), nf = in.ConsumeIntegralInRange<int>(0, 24);
  m.vertices.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) m.vertices(i, k) = i > 0 && in.ConsumeIntegralInRange<int>(0, 7) == 0 ? m.vertices(in.ConsumeIntegralInRange<int>(0, i - 1), k) : palette(in);
  m.triangles.resize(nf, 3);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) m.triangles(f, k) = index(in, nv);
  return m;
}

// A chain that follows real edges as far as it can: a walk over the faces.
std::vector<int> chain(FuzzedDataProvider& in, const cuv::MeshInput& m, int length) {
  std::vector<int> c;
  if (m.triangles.rows() == 0) return c;
  int t = in.ConsumeIntegralInRange<int>(0, int(m.triangles.rows()) - 1), k = in.ConsumeIntegralInRange<int>(0, 2);
  c.push_back(m.triangles(t, k));
  for (int i = 1; i < length; ++i) {
    if (in.ConsumeIntegralInRange<int>(0, 9) == 0) {
      c.push_back(index(in, int(m.vertices.rows())));
      continue;
    }
    // next vertex: along an edge of some face containing the last one
    const int last = c.back();
    int found = -1;
    const int start = in.ConsumeIntegralInRange<int>(0, int(m.triangles.rows()) - 1);
    for (int j = 0; j < m.triangles.rows() && found < 0; ++j) {
      const int f = (start + j) % int(m.triangles.rows());
      for (int q = 0; q < 3; ++q)
        if (m.triangles(f, q) == last) found = m.triangles(f, (q + 1 + in.ConsumeIntegralInRange<int>(0, 1)) % 3);
    }
    if (found < 0) break;
    c.push_back(found);
  }
  return c;
}

cuv::Constraint constraint(FuzzedDataProvider& in, const cuv::MeshInput& m) {
  cuv::Constraint c;
  c.type = static_cast<cuv::ConstraintType>(in.ConsumeIntegralInRange<int>(0, 5));
  switch (c.type) {
    case cuv::ConstraintType::Line:
      c.vertices = chain(in, m, in.ConsumeIntegralInRange<int>(1, 8));
      c.axis = in.PickValueInArray({char(0), 'u', 'v'});
      break;
    case cuv::ConstraintType::Circle:
      c.vertices = chain(in, m, in.ConsumeIntegralInRange<int>(2, 8));
      c.closed = true;
      break;
    case cuv::ConstraintType::Shape:
      c.vertices = chain(in, m, in.ConsumeIntegralInRange<int>(1, 8));
      c.closed = in.ConsumeBool() && c.vertices.size() >= 3;
      break;
    case cuv::ConstraintType::Region:
      // At least one face: an empty region is a known bug of lower_constraints.cpp
      // (DISABLED_EmptyRegionIsAnInputError in test_bad_input_regressions.cpp);
      // allow 0 again once it is fixed.
      for (int i = in.ConsumeIntegralInRange<int>(1, 6); i > 0; --i) c.faces.push_back(index(in, int(m.triangles.rows())));
      break;
    case cuv::ConstraintType::Angle:
      for (auto& e : c.edges) {
        const std::vector<int> two = chain(in, m, 2);
        e = {two.size() > 0 ? two[0] : 0, two.size() > 1 ? two[1] : index(in, int(m.vertices.rows()))};
      }
      c.degrees = in.ConsumeBool() ? in.PickValueInArray({0.0, 90.0, 180.0, -45.0, 360.0, 1e300})
                                   : in.ConsumeFloatingPointInRange<double>(-720, 720);
      break;
    case cuv::ConstraintType::Pin:
      c.vertex = index(in, int(m.vertices.rows()));
      c.uv = Eigen::Vector2d(palette(in), palette(in));
      break;
  }
  return c;
}

// The decoded input as an OBJ, a case file and the options, on stderr.
void print(const cuv::MeshInput& m, const cuv::Options& o) {
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    std::fprintf(stderr, "v %.17g %.17g %.17g\n", m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f)
    std::fprintf(stderr, "f %d %d %d\n", m.triangles(f, 0) + 1, m.triangles(f, 1) + 1, m.triangles(f, 2) + 1);
  std::fprintf(stderr, "#CASE\n{\"seams\": [");
  for (Eigen::Index s = 0; s < m.seams.rows(); ++s) std::fprintf(stderr, "%s[%d, %d]", s ? ", " : "", m.seams(s, 0), m.seams(s, 1));
  std::fprintf(stderr, "], \"constraints\": [");
  for (size_t i = 0; i < m.constraints.size(); ++i) {
    const cuv::Constraint& c = m.constraints[i];
    std::fprintf(stderr, "%s{\"type\": \"%s\"", i ? ", " : "", cuv::type_name(c.type));
    std::string list;
    for (int v : c.type == cuv::ConstraintType::Region ? c.faces : c.vertices) list += (list.empty() ? "" : ", ") + std::to_string(v);
    switch (c.type) {
      case cuv::ConstraintType::Line: case cuv::ConstraintType::Circle: case cuv::ConstraintType::Shape:
        std::fprintf(stderr, ", \"vertices\": [%s]", list.c_str());
        if (c.axis) std::fprintf(stderr, ", \"axis\": \"%c\"", c.axis);
        break;
      case cuv::ConstraintType::Region: std::fprintf(stderr, ", \"faces\": [%s]", list.c_str()); break;
      case cuv::ConstraintType::Angle:
        std::fprintf(stderr, ", \"edges\": [[%d, %d], [%d, %d]], \"degrees\": %.17g", c.edges[0][0], c.edges[0][1],
                     c.edges[1][0], c.edges[1][1], c.degrees);
        break;
      case cuv::ConstraintType::Pin:
        std::fprintf(stderr, ", \"vertex\": %d, \"uv\": [%.17g, %.17g]", c.vertex, c.uv.x(), c.uv.y());
        break;
    }
    std::fprintf(stderr, "%s}", c.type == cuv::ConstraintType::Shape && c.closed ? ", \"closed\": true" : "");
  }
  std::fprintf(stderr, "], \"options\": {\"max_iterations\": %d, \"flip_weight_increment\": %.17g}}\n",
               o.max_iterations, o.flip_weight_increment);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  cuv::MeshInput m = in.ConsumeBool() ? damaged_grid(in) : soup(in);
  const int n_seams = in.ConsumeIntegralInRange<int>(0, 6);
  m.seams.resize(n_seams, 2);
  for (int s = 0; s < n_seams; ++s) {
    const std::vector<int> e = chain(in, m, 2);
    m.seams(s, 0) = e.size() > 0 ? e[0] : index(in, int(m.vertices.rows()));
    m.seams(s, 1) = e.size() > 1 ? e[1] : index(in, int(m.vertices.rows()));
  }
  for (int i = in.ConsumeIntegralInRange<int>(0, 4); i > 0; --i) m.constraints.push_back(constraint(in, m));
  cuv::Options options;
  options.max_iterations = in.ConsumeIntegralInRange<int>(0, 6);
  options.flip_weight_increment = in.ConsumeFloatingPointInRange<double>(0.5, 20);
  options.threads = 1;
  if (std::getenv("CUV_FUZZ_PRINT")) print(m, options);  // to turn a finding into a test
  cuv_fuzz::expect_result_or_error(&m, [&] { return cuv::unwrap(m, options); });
  return 0;
}
