#pragma once
// Cancelling a solve, its progress, and the memory limit.
//
// The caller owns a SolveControl and points Options::control at it; any
// thread may set `cancel` while unwrap() runs. The solve polls the flag
// between islands, between an island's stages and before every numeric
// factorisation, and then throws Cancelled: no result, nothing half done.
//
// solve_island() opens an IslandScope on the thread that solves the island,
// so that code deep inside an island's stages (SparseCholesky, the
// re-weighting and refinement loops) can poll the flag and check the memory
// limit with poll_cancel() / check_memory() without an Options argument.

#include <atomic>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cuv/errors.h"
#include "cuv/options.h"

namespace cuv {

struct SolveControl {
  std::atomic<bool> cancel{false};     // set from any thread to stop the solve
  std::atomic<int> islands_done{0};    // progress, written by the solve
  std::atomic<int> islands_total{0};
};

inline bool cancel_requested(const Options& options) {
  return options.control != nullptr && options.control->cancel.load(std::memory_order_relaxed);
}

inline void throw_if_cancelled(const Options& options) {
  if (cancel_requested(options)) throw Cancelled("the unwrap was cancelled");
}

// The island the current thread is solving.
struct IslandContext {
  const Options* options = nullptr;
  std::string island;  // describe_island(): "island 0 (1000 faces, e.g. face 0)"
  double base_bytes = 0;  // held by the rest of the solve meanwhile (the set-up estimate)
  int threads = 1;        // threads the island's own stages may use (1 while islands run side by side)
  // Set when the work is no longer wanted: poll_cancel() then throws
  // Abandoned (work run ahead on a spare thread, local_repair.cpp; an
  // island's mending once another island has failed, solve_island.cpp).
  const std::atomic<bool>* abandon = nullptr;
  // Set once another island's solve has failed with an InputError: the
  // unwrap then returns no map, only the faults. The island's stages past
  // step 2 (which finds its own faults) only mend its map, so it skips them.
  const std::atomic<bool>* map_unwanted = nullptr;
  // The islands' workers that have run out of islands (parallel_for's
  // `idle`): threads the island's own stages may use on top of `threads`.
  const std::atomic<int>* idle_threads = nullptr;
};

// Thrown by poll_cancel() on a thread whose work was abandoned; caught by
// whoever started that work, never out of the library.
class Abandoned : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
inline thread_local const IslandContext* current_island = nullptr;
}

class IslandScope {
 public:
  explicit IslandScope(const IslandContext& context) : saved_(detail::current_island) {
    detail::current_island = &context;
  }
  ~IslandScope() { detail::current_island = saved_; }
  IslandScope(const IslandScope&) = delete;
  IslandScope& operator=(const IslandScope&) = delete;

 private:
  const IslandContext* saved_;
};

inline const IslandContext* current_island() { return detail::current_island; }

// The threads the island solved on this thread may use now (1 outside one).
inline int island_threads_now() {
  const IslandContext* c = current_island();
  if (c == nullptr) return 1;
  return c->threads + (c->idle_threads ? c->idle_threads->load(std::memory_order_relaxed) : 0);
}

// Throws Cancelled when the solve on this thread was cancelled, Abandoned
// when its work was (a no-op outside an island's solve).
inline void poll_cancel() {
  const IslandContext* c = current_island();
  if (c != nullptr && c->options != nullptr) throw_if_cancelled(*c->options);
  if (c != nullptr && c->abandon != nullptr && c->abandon->load(std::memory_order_relaxed))
    throw Abandoned("abandoned");
}

// Whether the island solved on this thread may skip what only mends its
// map (IslandContext::map_unwanted).
inline bool map_unwanted() {
  const IslandContext* c = current_island();
  return c != nullptr && c->map_unwanted != nullptr && c->map_unwanted->load(std::memory_order_relaxed);
}

// "3.1 GB", "12.0 MB", "512 kB".
inline std::string format_bytes(double bytes) {
  char text[32];
  if (bytes >= 1e9)
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  else if (bytes >= 1e6)
    std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  else
    std::snprintf(text, sizeof text, "%.0f kB", bytes / 1e3);
  return text;
}

// Throws MemoryLimitError when `bytes` (an estimate, made before the
// allocation) exceed the limit. `who` names what needs them ("island 0 (...)"),
// `what` what for ("its step 2 factorisation"); `remedy` how to get under it.
inline void check_memory_limit(const Options& options, double bytes, const std::string& who,
                               const std::string& what,
                               const std::string& remedy = "split the mesh with seams") {
  if (!(options.memory_limit_mb > 0)) return;
  const double limit = options.memory_limit_mb * 1e6;
  if (bytes <= limit) return;
  throw MemoryLimitError(who + " needs about " + format_bytes(bytes) + " for " + what +
                         ", over the " + format_bytes(limit) +
                         " memory limit: raise the limit or " + remedy);
}

// The same for the island solved on this thread (a no-op outside one):
// `bytes` for `what`, on top of the context's base_bytes.
inline void check_memory(double bytes, const std::string& what) {
  const IslandContext* c = current_island();
  if (c == nullptr || c->options == nullptr || !(c->options->memory_limit_mb > 0)) return;
  const double limit = c->options->memory_limit_mb * 1e6;
  if (bytes + c->base_bytes <= limit) return;
  std::string message = c->island + " needs about " + format_bytes(bytes) + " for " + what;
  if (c->base_bytes > 0)
    message += " (" + format_bytes(bytes + c->base_bytes) + " with the rest of the solve)";
  throw MemoryLimitError(message + ", over the " + format_bytes(limit) +
                         " memory limit: raise the limit or split the mesh with seams");
}

}  // namespace cuv
