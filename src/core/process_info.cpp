#include "ishape/core/process_info.h"

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <fstream>

namespace ishape {

namespace {
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k(key);
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::stol(line.substr(k.size())) * 1024;
  return 0;
}
}  // namespace

long peak_rss_bytes() { return status_kb("VmHWM:"); }
long current_rss_bytes() { return status_kb("VmRSS:"); }

void return_free_heap() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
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
