#include "eval_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include <fmt/format.h>

namespace emma::cli {

EvalProgress::EvalProgress(int total_runs, int workers)
    : total_(std::max(1, total_runs)),
      terminal_(isatty(STDERR_FILENO) != 0),
      running_(static_cast<std::size_t>(std::max(1, workers)), 0.0) {}

void EvalProgress::start(int worker, const std::string& what) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++started_;
  latest_ = what;
  running_[static_cast<std::size_t>(worker)] = 0.0;
  if (terminal_)
    draw();
  else
    std::cerr << fmt::format("emma eval: [{}/{}] {}\n", started_, total_, what);
}

void EvalProgress::tick(int worker, double t, double duration) {
  if (!terminal_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  running_[static_cast<std::size_t>(worker)] = duration > 0.0 ? std::clamp(t / duration, 0.0, 1.0) : 0.0;
  draw();
}

void EvalProgress::finish(int worker) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++finished_;
  running_[static_cast<std::size_t>(worker)] = 0.0;
  if (terminal_) draw();
}

void EvalProgress::close() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_) std::cerr << '\n';
}

void EvalProgress::draw() {
  double done = finished_;
  for (double f : running_) done += f;
  const int width = 30;
  const int filled = std::clamp(static_cast<int>(width * done / total_), 0, width);
  std::cerr << fmt::format("\r[{}{}] {:3d}/{} {:<60.60}", std::string(filled, '#'),
                           std::string(width - filled, '.'), started_, total_, latest_)
            << std::flush;
}

}  // namespace emma::cli
