// bench/bench_util.h — small helpers shared by the benchmark programs.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "ishape/core/process_info.h"

namespace ishape::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The median (upper middle for an even count) of the values.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Measure {
  std::map<std::string, double> seconds;  // "total" and stages
  long peak = 0;
};

// Runs f in a child process (so its peak memory is its own); f returns the stage seconds.
template <class F>
Measure in_child(F f) {
  int fd[2];
  if (pipe(fd) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    std::map<std::string, double> s = f();
    std::string out = "peak " + std::to_string(peak_rss_bytes()) + "\n";
    for (const auto& [k, v] : s) out += k + " " + std::to_string(v) + "\n";
    if (write(fd[1], out.data(), out.size()) < 0) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  const std::string text = read_until_closed(fd[0]);
  waitpid(pid, nullptr, 0);
  Measure m;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t sp = line.rfind(' ');
    const std::string key = line.substr(0, sp);
    if (key == "peak") m.peak = std::stol(line.substr(sp + 1));
    else m.seconds[key] = std::stod(line.substr(sp + 1));
  }
  return m;
}

}  // namespace ishape::bench
