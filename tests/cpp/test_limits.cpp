// Cancelling a solve (Options::control) and the memory limit
// (Options::memory_limit_mb): both refuse with a typed error and return
// nothing; without them the same input unwraps.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "cuv/cancel.h"
#include "cuv/errors.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/unwrap.h"
#include "mesh_fixtures.h"
#include "test_support.h"

namespace {

using Clock = std::chrono::steady_clock;
using cuv_test::thrown_message;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A bumpy grid, so step 2 has work to do.
cuv::MeshInput bumpy(int n) {
  return cuv_test::grid(n, [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); });
}

TEST(Cancel, ASetFlagStopsBeforeAnyWork) {
  cuv::SolveControl control;
  control.cancel = true;
  cuv::Options options;
  options.control = &control;
  EXPECT_THROW(cuv::unwrap(bumpy(4), options), cuv::Cancelled);
}

TEST(Cancel, AnUnsetFlagChangesNothing) {
  cuv::SolveControl control;
  cuv::Options options;
  options.control = &control;
  const cuv::MeshInput mesh = bumpy(8);
  const cuv::Result with = cuv::unwrap(mesh, options);
  const cuv::Result without = cuv::unwrap(mesh);
  EXPECT_TRUE(with.uv.isApprox(without.uv, 0.0) || with.uv == without.uv);
  EXPECT_EQ(control.islands_total.load(), 1);
  EXPECT_EQ(control.islands_done.load(), 1);
}

TEST(Cancel, FromAnotherThreadDuringABigSolve) {
  const cuv::MeshInput mesh = bumpy(400);  // 320k triangles: seconds of work
  cuv::SolveControl control;
  cuv::Options options;
  options.control = &control;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    control.cancel = true;
  });
  const auto start = Clock::now();
  bool cancelled = false;
  try {
    cuv::unwrap(mesh, options);
  } catch (const cuv::Cancelled&) {
    cancelled = true;
  }
  const double took = seconds_since(start);
  canceller.join();
  EXPECT_TRUE(cancelled) << "the solve finished in " << took << " s before the flag was seen";
  // The flag is polled between stages and before each factorisation; one
  // stage of this mesh takes well under this on the test machine.
  EXPECT_LT(took, 6.0);
}

TEST(Cancel, ManyIslandsStopBetweenIslands) {
  // 400 separate 8x8 grids, cancelled once 5 are solved. Each island takes
  // long enough (a fraction of a millisecond) that the canceller, which may
  // wait for a core on a loaded machine, sets the flag long before the last
  // one: with single triangles the solve sometimes finished first.
  const cuv::MeshInput one = cuv_test::grid(8);
  const int k = 400, nv = static_cast<int>(one.vertices.rows()), nt = static_cast<int>(one.triangles.rows());
  cuv::MeshInput mesh;
  mesh.vertices.resize(k * nv, 3);
  mesh.triangles.resize(k * nt, 3);
  for (int i = 0; i < k; ++i) {
    mesh.vertices.middleRows(i * nv, nv) = one.vertices;
    mesh.vertices.middleRows(i * nv, nv).col(0).array() += 2.0 * i;
    mesh.triangles.middleRows(i * nt, nt) = one.triangles.array() + i * nv;
  }
  cuv::SolveControl control;
  cuv::Options options;
  options.control = &control;
  options.threads = 1;
  std::thread canceller([&] {
    while (control.islands_done.load() < 5) std::this_thread::yield();
    control.cancel = true;
  });
  EXPECT_THROW(cuv::unwrap(mesh, options), cuv::Cancelled);
  canceller.join();
  EXPECT_LT(control.islands_done.load(), k);
}

TEST(MemoryLimit, AFewMegabytesRefuseABigGridNamingTheLimit) {
  cuv::Options options;
  options.memory_limit_mb = 4;
  const std::string message = thrown_message<cuv::MemoryLimitError>(
      [&] { cuv::unwrap(bumpy(100), options); });  // 20000 triangles
  ASSERT_FALSE(message.empty()) << "no MemoryLimitError";
  EXPECT_TRUE(std::regex_search(
      message, std::regex("^the mesh \\(20000 faces\\) needs about [0-9.]+ MB for its set-up, "
                          "over the 4\\.0 MB memory limit: raise the limit or unwrap fewer "
                          "faces at once$")))
      << message;
  options.memory_limit_mb = 0;  // no limit
  EXPECT_NO_THROW(cuv::unwrap(bumpy(100), options));
  options.memory_limit_mb = 4000;  // a roomy one
  EXPECT_NO_THROW(cuv::unwrap(bumpy(100), options));
}

TEST(MemoryLimit, AnIslandsFactorisationOverTheLimitIsRefusedBeforeItIsAllocated) {
  // 80000 triangles: the set-up estimate (40 MB) fits under 45 MB, with a
  // factorisation on top it does not.
  cuv::Options options;
  options.memory_limit_mb = 45;
  const std::string message =
      thrown_message<cuv::MemoryLimitError>([&] { cuv::unwrap(bumpy(200), options); });
  ASSERT_FALSE(message.empty()) << "no MemoryLimitError";
  EXPECT_TRUE(std::regex_search(
      message,
      std::regex("^island 0 \\(80000 faces, e\\.g\\. face 0\\) needs about [0-9.]+ MB for its "
                 "step [12] factorisation \\([0-9.]+ MB with the rest of the solve\\), over the "
                 "45\\.0 MB memory limit: raise the limit or split the mesh with seams$")))
      << message;
}

TEST(MemoryLimit, IsAlsoASolverError) {
  cuv::Options options;
  options.memory_limit_mb = 0.01;
  EXPECT_THROW(cuv::unwrap(bumpy(10), options), cuv::SolverError);
}

// The factorisation's own check: after the symbolic analysis, before the
// numeric factorisation, inside an island's scope.
TEST(MemoryLimit, TheFactorisationIsCheckedAfterItsAnalysis) {
  const int n = 20000;
  Eigen::SparseMatrix<double> A(n, n);  // a 1D Laplacian plus the identity
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 3.0);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
  }
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();

  cuv::Options options;
  options.memory_limit_mb = 0.1;  // the factor has ~40000 nonzeros: ~0.5 MB
  const cuv::IslandContext context{&options, "island 7 (12 faces, e.g. face 3)"};
  {
    const cuv::IslandScope scope(context);
    cuv::SparseCholesky cholesky("step 2");
    const std::string message =
        thrown_message<cuv::MemoryLimitError>([&] { cholesky.factorize(A); });
    EXPECT_FALSE(message.empty()) << "no MemoryLimitError";
    EXPECT_TRUE(std::regex_search(
        message, std::regex("^island 7 \\(12 faces, e\\.g\\. face 3\\) needs about [0-9.]+ [kM]B "
                            "for its step 2 factorisation, over the 100 kB memory limit: "
                            "raise the limit or split the mesh with seams$")))
        << message;
    EXPECT_EQ(cholesky.stats().factorizations, 0);  // refused before the numeric work
  }
  cuv::SparseCholesky outside("step 2");  // no island scope: no limit applies
  EXPECT_NO_THROW(outside.factorize(A));
  EXPECT_GT(outside.stats().estimated_bytes, 0.0);
}

TEST(MemoryLimit, TheCancelFlagIsPolledBeforeEachFactorisation) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 2;
  A.insert(1, 1) = 2;
  A.makeCompressed();
  cuv::SolveControl control;
  control.cancel = true;
  cuv::Options options;
  options.control = &control;
  const cuv::IslandContext context{&options, "island 0"};
  const cuv::IslandScope scope(context);
  cuv::SparseCholesky cholesky("step 2");
  EXPECT_THROW(cholesky.factorize(A), cuv::Cancelled);
}

// The CLI's options file: "memory_limit_mb" (exit 3, the one-line message,
// no output), and its value checked (exit 2).
TEST(MemoryLimit, TheCliTakesItFromTheOptionsFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(CUV_TEST_TMPDIR) / "limits";
  fs::create_directories(dir);
  const cuv::MeshInput mesh = bumpy(60);  // 7200 triangles: 3.6 MB of set-up
  {
    std::ofstream obj(dir / "grid.obj");
    for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
      obj << "v " << mesh.vertices(v, 0) << " " << mesh.vertices(v, 1) << " " << mesh.vertices(v, 2) << "\n";
    for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f)
      obj << "f " << mesh.triangles(f, 0) + 1 << " " << mesh.triangles(f, 1) + 1 << " "
          << mesh.triangles(f, 2) + 1 << "\n";
  }
  auto run = [&](const std::string& options, std::string& err) {
    std::ofstream(dir / "case.json") << R"({"options": )" << options << "}";
    fs::remove(dir / "out.obj");
    const std::string command = std::string("'") + CUV_CLI_PATH + "' unwrap '" +
                                (dir / "grid.obj").string() + "' --constraints '" +
                                (dir / "case.json").string() + "' -o '" +
                                (dir / "out.obj").string() + "' 2>'" + (dir / "err.txt").string() + "'";
    const int raw = std::system(command.c_str());
    std::ifstream in(dir / "err.txt");
    std::stringstream text;
    text << in.rdbuf();
    err = text.str();
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  std::string err;
  EXPECT_EQ(run(R"({"memory_limit_mb": 1})", err), 3);
  EXPECT_EQ(err,
            "cuv: error: the mesh (7200 faces) needs about 3.6 MB for its set-up, over the 1.0 MB "
            "memory limit: raise the limit or unwrap fewer faces at once\n");
  EXPECT_FALSE(fs::exists(dir / "out.obj"));
  EXPECT_EQ(run(R"({"memory_limit_mb": -1})", err), 2);
  EXPECT_NE(err.find("\"options.memory_limit_mb\" must be a non-negative number (0: no limit)"),
            std::string::npos)
      << err;
  EXPECT_EQ(run(R"({"memory_limit_mb": 0})", err), 0) << err;
  EXPECT_TRUE(fs::exists(dir / "out.obj"));
}

}  // namespace
