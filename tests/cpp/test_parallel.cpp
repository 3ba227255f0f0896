// The OpenMP setting the solve's threads run under (parallel.h): libgomp
// keeps max-active-levels per thread, so a setting made on the calling
// thread alone leaves the solve's other threads opening regions of 4.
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

}  // namespace
}  // namespace cuv_test
