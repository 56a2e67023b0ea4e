#include "ishape/core/process_info.h"

#include <unistd.h>

#include <fstream>

namespace ishape {

long peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) * 1024;
  return 0;
}

std::string read_until_closed(int fd) {
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) text.append(buf, std::size_t(n));
  close(fd);
  return text;
}

}  // namespace ishape
