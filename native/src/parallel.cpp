#include "cuv/parallel.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <optional>
#include <thread>

#include "cuv/cancel.h"
#include "cuv/errors.h"

namespace cuv {
namespace {

// A function of a library already in the process: global, or loaded
// locally with this module (Python imports extension modules with
// RTLD_LOCAL, and CHOLMOD's BLAS and OpenMP come with them); null if none.
void* loaded_function(const char* name, std::initializer_list<const char*> libraries) {
  if (void* f = dlsym(RTLD_DEFAULT, name)) return f;
  for (const char* library : libraries)
    if (void* handle = dlopen(library, RTLD_LAZY | RTLD_NOLOAD)) {
      void* f = dlsym(handle, name);
      dlclose(handle);  // drops only the reference RTLD_NOLOAD added
      if (f) return f;
    }
  return nullptr;
}

constexpr std::initializer_list<const char*> kBlas = {"libopenblas.so.0", "libblas.so.3"};
constexpr std::initializer_list<const char*> kOpenMp = {"libgomp.so.1"};

}  // namespace

int thread_count(int n, int threads_wanted) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(n, threads_wanted > 0 ? threads_wanted : hardware));
}

int threads_available(int threads_wanted) {
  return thread_count(std::numeric_limits<int>::max(), threads_wanted);
}

std::vector<int> largest_first(int n, const std::function<size_t(int)>& size) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size(a) > size(b); });
  return order;
}

void parallel_for(const std::vector<int>& order, int threads_wanted,
                  const std::function<void(int)>& job, std::atomic<int>* idle) {
  const int n = static_cast<int>(order.size());
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  const IslandContext* island = current_island();
  auto worker = [&] {
    const SerialOpenMp serial_openmp;  // per thread (parallel.h)
    std::optional<IslandScope> scope;
    if (island) scope.emplace(*island);
    for (int k = next++; k < n; k = next++) {
      try {
        job(order[k]);
      } catch (...) {
        errors[order[k]] = std::current_exception();
      }
    }
    if (idle) ++*idle;
  };
  const int threads = thread_count(n, threads_wanted);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  // The first error in index order; if it is an InputError, the other
  // jobs' InputErrors come with it (errors.h): one pass finds them all.
  std::vector<InputError> input_errors;
  for (auto& e : errors) {
    if (!e) continue;
    try {
      std::rethrow_exception(e);
    } catch (const InputError& error) {
      input_errors.push_back(error);
    } catch (...) {
      if (input_errors.empty()) throw;
    }
  }
  throw_together(input_errors);
}

bool run_with_ahead(int threads, const Options& options, const std::function<bool()>& first,
                    const std::function<void()>& ahead) {
  std::atomic<bool> abandon{false};
  bool ahead_done = false;
  parallel_for({0, 1}, std::min(threads, 2), [&](int job) {
    if (job == 0) {
      try {
        if (!first()) abandon = true;
      } catch (...) {
        abandon = true;
        throw;
      }
      return;
    }
    if (abandon) return;  // (one thread: `first` did not need it)
    IslandContext beside = current_island() ? *current_island() : IslandContext{&options, "", 0.0, 1};
    beside.abandon = &abandon;
    const IslandScope scope(beside);
    try {
      ahead();
      ahead_done = true;
    } catch (const Cancelled&) {
      throw;  // the caller's cancel
    } catch (...) {
      // abandoned, or failed (the memory limit, say)
    }
  });
  return ahead_done;
}

RuntimeSetting::RuntimeSetting(const char* getter, const char* setter,
                               std::initializer_list<const char*> libraries, int value) {
  const auto get = reinterpret_cast<int (*)()>(loaded_function(getter, libraries));
  set_ = reinterpret_cast<void (*)(int)>(loaded_function(setter, libraries));
  if (!get || !set_) {
    set_ = nullptr;
    return;
  }
  saved_ = get();
  if (saved_ == value) set_ = nullptr;  // (nothing to set or restore)
  else set_(value);
}

RuntimeSetting::~RuntimeSetting() {
  if (set_) set_(saved_);
}

BlasThreads::BlasThreads(int threads) {
  if (threads >= 1) threads_.emplace("openblas_get_num_threads", "openblas_set_num_threads", kBlas, threads);
}

void stop_blas_thread_pool() {
  // 1: the pthreads build (2 would be OpenMP's, whose threads are libgomp's)
  const auto parallel = reinterpret_cast<int (*)()>(loaded_function("openblas_get_parallel", kBlas));
  const auto set = reinterpret_cast<void (*)(int)>(loaded_function("openblas_set_num_threads", kBlas));
  // (OpenBLAS's own fork handler calls it; the pool comes back on demand)
  const auto shutdown = reinterpret_cast<int (*)()>(loaded_function("blas_thread_shutdown_", kBlas));
  if (!parallel || parallel() != 1 || !set || !shutdown) return;
  set(1);  // (before the shutdown: setting the threads restarts a stopped pool)
  shutdown();
}

SerialOpenMp::SerialOpenMp()
    : levels_("omp_get_max_active_levels", "omp_set_max_active_levels", kOpenMp, 0) {}

}  // namespace cuv
