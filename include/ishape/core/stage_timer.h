// include/ishape/core/stage_timer.h
#pragma once
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace ishape {

// Wall-clock seconds per named pipeline stage, in the order the stages ran. When `progress` is
// on, each finished stage is announced on stderr (for users watching long runs).
class StageTimer {
 public:
  explicit StageTimer(bool progress = false) : progress_(progress) {}

  void start(std::string stage);
  void stop();  // ends the running stage, if any
  // A line on stderr when progress is on (why a run takes another turn, say).
  void note(const std::string& line) const;
  const std::vector<std::pair<std::string, double>>& seconds() const { return done_; }
  double total() const;
  void set_progress(bool on) { progress_ = on; }

 private:
  bool progress_;
  std::string running_;
  std::chrono::steady_clock::time_point begin_;
  std::vector<std::pair<std::string, double>> done_;
};

}  // namespace ishape
