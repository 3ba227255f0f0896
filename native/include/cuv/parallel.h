#pragma once
// Threads for independent jobs: islands (unwrap.cpp) and the clusters of a
// local repair (local_repair.cpp).

#include <atomic>
#include <functional>
#include <initializer_list>
#include <optional>
#include <vector>

namespace cuv {

// The number of threads parallel_for uses for n jobs: threads_wanted, or
// the hardware's when it is 0, and never more than n.
int thread_count(int n, int threads_wanted);

// The threads wanted, or the hardware's when 0: what one job may use alone.
int threads_available(int threads_wanted);

// Job indices 0..n-1, the largest first (size(i)), ties in index order: the
// order parallel_for balances best in.
std::vector<int> largest_first(int n, const std::function<size_t(int)>& size);

// Runs job(order[k]) for k in [0, n) on thread_count(n, threads_wanted)
// threads, taking the jobs in that order (largest first balances the
// threads); rethrows the error of the lowest failing index so the message
// does not depend on thread timing, and if that is an InputError, with the
// other jobs' InputErrors in its `also`. Each worker runs inside the calling
// thread's island scope (cancel polls and the memory limit, cancel.h).
// With `idle`, each worker that finds no job left adds 1 to it before it
// ends (and the caller's thread, which works too, after its last job): a
// job still running may use that many threads more (unwrap.cpp: an island
// left alone with its whole-island untangling, refine_stage.cpp).
void parallel_for(const std::vector<int>& order, int threads_wanted,
                  const std::function<void(int)>& job, std::atomic<int>* idle = nullptr);

struct Options;  // cuv/options.h

// Two jobs side by side on up to `threads` threads (on one, in turn):
// `first`, and `ahead`, work run in case `first` needs it. `first` returns
// whether it still does; once it does not, or throws, `ahead` is abandoned
// (poll_cancel() throws Abandoned inside it) or skipped. Returns whether
// `ahead` ran to its end. Its errors but a cancel are dropped: whoever
// needs its work runs it again in turn, and its error then counts. Outside
// an island's scope, `options` gives `ahead` its cancel polls.
bool run_with_ahead(int threads, const Options& options, const std::function<bool()>& first,
                    const std::function<void()>& ahead);

// An int setting of a runtime library already in the process (the BLAS,
// OpenMP), found at run time by its getter and setter: set to `value`
// while this lives, restored after; a no-op where the library or the
// functions are missing. A value the setting already has is not set again
// (setting OpenBLAS's threads restarts its thread pool if stopped, see
// stop_blas_thread_pool).
class RuntimeSetting {
 public:
  RuntimeSetting(const char* getter, const char* setter, std::initializer_list<const char*> libraries,
                 int value);
  ~RuntimeSetting();
  RuntimeSetting(const RuntimeSetting&) = delete;
  RuntimeSetting& operator=(const RuntimeSetting&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int saved_ = 0;
};

// OpenBLAS runs its own threads under CHOLMOD's supernodal factorisation,
// but the solver itself runs factorisations side by side (islands, step 2
// beside step 1, the clusters of a repair). While this lives, each BLAS
// call runs on `threads` threads (fewer than 1: the setting is left as it
// is): two levels of threads on the same cores only contend, and
// OpenBLAS's idle threads spin. On 2 cores (so one BLAS thread throughout
// an unwrap), measured with the CLI, best of 3-4 interleaved: man 0.77 ->
// 0.72 s (its repair's two clusters beside the spinning BLAS threads),
// bunny00, a 300k grid with constraints and the 1M grid within 2%; with
// OPENBLAS_NUM_THREADS=1 (no BLAS threads at all) none was slower either.
// The reference BLAS has no such setting.
class BlasThreads {
 public:
  explicit BlasThreads(int threads);

 private:
  std::optional<RuntimeSetting> threads_;
};

// For a process of its own (the CLI): OpenBLAS to one thread and its idle
// worker threads stopped. OpenBLAS starts them when it loads, and each
// spins (sched_yield) for about 0.1 s before it sleeps: through most of
// a small unwrap, on the core that step 2's worker and the repair's second
// thread need (fandisk, perf: the spinning thread took as many samples as
// the main one; step 1's and step 2's factorisations side by side took
// 9.0 and 7.0 ms instead of 5.1 and 4.6). A BlasThreads of more than one
// thread starts the pool again. Through the CLI, medians of 5-7
// interleaved: the solve 0.70-0.94 of its time (man 0.172 -> 0.132 s),
// as with OPENBLAS_NUM_THREADS=1. Inside Blender the pool has long been
// asleep when the add-on runs (the operator's time the same with
// OPENBLAS_NUM_THREADS=1), so the module leaves it alone. A no-op without
// OpenBLAS's pthreads build.
void stop_blas_thread_pool();

// CHOLMOD (Debian's build) runs small loops of its supernodal factorisation
// and its updates as OpenMP regions of 4 threads, whatever the machine; on
// 2 cores, beside OpenBLAS's threads, those only contend. While this lives,
// every OpenMP region its thread opens runs on that thread alone
// (max-active-levels 0, restored after). libgomp keeps the setting per
// thread, so unwrap() sets it, and so does every thread the solve starts
// (parallel_for's, StitchAhead's): without that, the local repair's second
// thread opened regions of 4 whose idle threads spun (man: 15% of the
// samples in libgomp; with the setting there too, man's repair 0.506 ->
// 0.319 s, bunny00's solve 0.341 -> 0.311 s). (CHOLMOD's regions are not
// nested in ours, so nothing else changes.)
// Measured with the CLI, the solve without file input and output, best of
// 5 interleaved: armadillo 0.78 -> 0.68 s, diplodocus 0.60 -> 0.54 s,
// lion 0.098 -> 0.090 s, bunny00 0.84 -> 0.81 s, the same as with
// OMP_THREAD_LIMIT=1 (which is read only when the runtime loads); a 100k
// grid unchanged. A CHOLMOD without OpenMP has no such setting.
class SerialOpenMp {
 public:
  SerialOpenMp();

 private:
  RuntimeSetting levels_;
};

}  // namespace cuv
