// The runtime libraries' threads (parallel.h). libgomp keeps
// max-active-levels per thread, so a setting made on the calling thread
// alone leaves the solve's other threads opening regions of 4; and the CLI
// stops OpenBLAS's idle pool, which must come back where it is wanted.
#include <dirent.h>
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "cuv/parallel.h"

namespace cuv_test {
namespace {

using Getter = int (*)();

// omp_get_max_active_levels of the OpenMP runtime CHOLMOD brought in, if any.
Getter max_active_levels() {
  return reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
}

TEST(Parallel, EveryWorkerThreadRunsOpenMpRegionsOnItsOwn) {
  const Getter get = max_active_levels();
  if (!get) GTEST_SKIP() << "no OpenMP runtime in the process (a CHOLMOD without OpenMP)";
  const int before = get();
  std::vector<int> seen;
  {
    const cuv::SerialOpenMp serial;  // as unwrap() does on its thread
    EXPECT_EQ(get(), 0);
    std::mutex lock;
    cuv::parallel_for({0, 1, 2, 3, 4, 5, 6, 7}, 2, [&](int) {
      const int levels = get();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // both threads take jobs
      const std::lock_guard<std::mutex> guard(lock);
      seen.push_back(levels);
    });
  }
  ASSERT_EQ(seen.size(), 8u);
  for (int levels : seen) EXPECT_EQ(levels, 0);
  EXPECT_EQ(get(), before);  // restored
}

// The threads of this process.
int process_threads() {
  int n = 0;
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) return -1;
  while (const dirent* entry = readdir(tasks)) n += entry->d_name[0] != '.';
  closedir(tasks);
  return n;
}

using Dgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*,
                       const double*, const int*, const double*, const int*, const double*, double*,
                       const int*);

// C = A B through the process's BLAS, A (n x n) all ones and B = 2 I: every
// entry of C should be 2.
bool blas_multiplies(Dgemm dgemm, int n) {
  std::vector<double> a(n * n, 1.0), b(n * n, 0.0), c(n * n, -1.0);
  for (int i = 0; i < n; ++i) b[i * n + i] = 2.0;
  const double one = 1.0, zero = 0.0;
  dgemm("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
  for (double x : c)
    if (x != 2.0) return false;
  return true;
}

// The CLI stops OpenBLAS's idle pool (its threads spin through a small
// unwrap); BLAS still works on one thread, and a BlasThreads of two starts
// the pool again, for as long as it lives.
TEST(Parallel, StoppedBlasPoolRunsOnOneThreadAndComesBackWhenAsked) {
  const auto get = reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  const auto dgemm = reinterpret_cast<Dgemm>(dlsym(RTLD_DEFAULT, "dgemm_"));
  const auto parallel = reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
  if (!get || !parallel || parallel() != 1 || !dlsym(RTLD_DEFAULT, "blas_thread_shutdown_") || !dgemm)
    GTEST_SKIP() << "not OpenBLAS's pthreads build";
  const int blas_threads = get();
  if (blas_threads < 2) GTEST_SKIP() << "OpenBLAS runs on one thread here (no pool to stop)";
  const int threads = process_threads();
  cuv::stop_blas_thread_pool();
  EXPECT_EQ(get(), 1);
  EXPECT_EQ(process_threads(), threads - (blas_threads - 1));  // the pool's workers are gone
  EXPECT_TRUE(blas_multiplies(dgemm, 300));
  EXPECT_EQ(process_threads(), threads - (blas_threads - 1));  // and stay gone on one thread
  {
    const cuv::BlasThreads one(1);  // as unwrap() sets it on two cores: no restart
    EXPECT_EQ(process_threads(), threads - (blas_threads - 1));
  }
  {
    const cuv::BlasThreads two(2);
    EXPECT_EQ(get(), 2);
    EXPECT_GT(process_threads(), threads - (blas_threads - 1));
    EXPECT_TRUE(blas_multiplies(dgemm, 300));
  }
  EXPECT_EQ(get(), 1);
  EXPECT_TRUE(blas_multiplies(dgemm, 300));
}

}  // namespace
}  // namespace cuv_test
