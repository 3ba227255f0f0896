#include "test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cuv_test {

namespace fs = std::filesystem;

std::string scratch_path(const std::string& group, const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(CUV_TEST_TMPDIR) / group;
  if (test) dir /= std::string(test->test_suite_name()) + "." + test->name();
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

CommandRun run_cuv(const std::string& args, const std::string& group) {
  const std::string out = scratch_path(group, "stdout.txt"), err = scratch_path(group, "stderr.txt");
  const std::string command = std::string("'") + CUV_CLI_PATH + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  CommandRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = read_text(out);
  run.err = read_text(err);
  return run;
}

ObjFile read_obj(const std::string& path) {
  ObjFile obj;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "v") {
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      obj.v.push_back(p);
    } else if (key == "vt") {
      Eigen::Vector2d t;
      s >> t.x() >> t.y();
      obj.vt.push_back(t);
    } else if (key == "f") {
      std::vector<std::pair<int, int>> face;
      std::string corner;
      while (s >> corner) {
        const auto slash = corner.find('/');
        const int vt = slash == std::string::npos ? -1 : std::stoi(corner.substr(slash + 1)) - 1;
        face.emplace_back(std::stoi(corner.substr(0, slash)) - 1, vt);
      }
      obj.faces.push_back(face);
    }
  }
  return obj;
}

std::string unwrap_error(const cuv::MeshInput& in) {
  return input_error([&] { cuv::unwrap(in); });
}

Eigen::SparseMatrix<double> grid_laplacian(int g, bool upper_too) {
  std::vector<Eigen::Triplet<double>> t;
  auto spring = [&](int a, int b, double w) {
    t.emplace_back(a, a, w);
    t.emplace_back(b, b, w);
    t.emplace_back(std::max(a, b), std::min(a, b), -w);
    if (upper_too) t.emplace_back(std::min(a, b), std::max(a, b), -w);
  };
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const int v = i * g + j;
      t.emplace_back(v, v, 1e-2);
      if (j + 1 < g) spring(v, v + 1, 1.0 + 0.1 * ((v * 7) % 5));
      if (i + 1 < g) spring(v, v + g, 1.0 + 0.1 * ((v * 3) % 7));
    }
  Eigen::SparseMatrix<double> A(g * g, g * g);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace cuv_test
