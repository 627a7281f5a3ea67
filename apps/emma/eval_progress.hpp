// `emma eval`'s progress on stderr, from any number of worker threads: on a terminal one bar (the runs
// finished plus the running ones' simulated fractions), otherwise a line as each run starts, never two
// workers' text mixed within a line.
#pragma once

#include <mutex>
#include <string>
#include <vector>

namespace emma::cli {

class EvalProgress {
 public:
  EvalProgress(int total_runs, int workers);
  // `worker` (0 .. workers - 1) starts the run described by `what`.
  void start(int worker, const std::string& what);
  // The worker's run has simulated t of duration seconds.
  void tick(int worker, double t, double duration);
  void finish(int worker);
  // Ends the bar's line (call once, after every run).
  void close();

 private:
  void draw();  // the bar, under the lock

  std::mutex mutex_;
  const int total_;
  const bool terminal_;
  int started_ = 0, finished_ = 0;
  std::vector<double> running_;  // per worker, the simulated fraction of its run
  std::string latest_;           // the last run started
};

}  // namespace emma::cli
