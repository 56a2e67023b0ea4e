#include "ishape/core/stage_timer.h"

#include <cstdio>

namespace ishape {

void StageTimer::start(std::string stage) {
  if (stage == running_) return;  // already running: one entry, one announcement
  stop();
  running_ = std::move(stage);
  if (progress_) std::fprintf(stderr, "ishape: %s ...\n", running_.c_str());
  begin_ = std::chrono::steady_clock::now();
}

void StageTimer::stop() {
  if (running_.empty()) return;
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
  if (progress_) std::fprintf(stderr, "ishape: %s done in %.3f s\n", running_.c_str(), s);
  done_.emplace_back(std::move(running_), s);
  running_.clear();
}

void StageTimer::note(const std::string& line) const {
  if (progress_) std::fprintf(stderr, "ishape: %s\n", line.c_str());
}

double StageTimer::total() const {
  double t = 0;
  for (const auto& [name, s] : done_) t += s;
  return t;
}

}  // namespace ishape
