// Independent tasks on several threads (`emma eval --jobs J`): which thread runs a task, and when, never
// changes what the task computes, so the caller keeps results by task index, not by finishing order.
#pragma once

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace emma::cli {

// The cores this process may run on (its affinity mask: what taskset, cgroups and SLURM's --cpus-per-task
// leave it), else what the machine has.
inline int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Calls task(index, worker) for each index in [0, count), taken in increasing order by `jobs` threads (this
// one is worker 0). After a task throws no new one starts; once all have stopped, the exception of the
// lowest index is rethrown.
template <class Task>
void run_on_workers(std::size_t count, int jobs, const Task& task) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(count);
  const auto work = [&](int worker) {
    for (std::size_t i = 0; !failed && (i = next++) < count;) {
      try {
        task(i, worker);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const int threads =
      static_cast<int>(std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, jobs))));
  std::vector<std::thread> others;
  for (int w = 1; w < threads; ++w) others.emplace_back(work, w);
  work(0);
  for (std::thread& t : others) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace emma::cli
