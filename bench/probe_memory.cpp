// ishape_probe_memory: how fast this machine hands out fresh memory. Maps SIZE GB, touches one
// byte per 4 KB page with T threads, with and without transparent huge pages, and prints the
// rate. On the virtual machines this project is measured on, memory the guest has not used lately
// is backed page by page on first touch, far slower than zeroing: that cost lands in every stage
// that allocates beyond its earlier peak (docs/performance-3d.md, session 28).
//
//   ishape_probe_memory [--gb SIZE] [--repeat R]
#include <sys/mman.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace {
double touch(std::size_t bytes, int threads, bool huge) {
  char* p = static_cast<char*>(mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
  if (p == MAP_FAILED) return -1;
  if (huge) madvise(p, bytes, MADV_HUGEPAGE);
  const auto t = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([=] {
      volatile char* c = p;
      for (std::size_t i = bytes / threads * k; i < bytes / threads * (k + 1); i += 4096) c[i] = 1;
    });
  for (auto& th : pool) th.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  munmap(p, bytes);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ishape_probe_memory: first-touch rate of fresh memory, 4 KB pages and huge pages, 1 and 2 threads"};
  double gb = 1;
  int repeat = 2;
  app.add_option("--gb", gb, "memory to map and touch per measurement")->check(CLI::Range(0.01, 16.0));
  app.add_option("--repeat", repeat, "rounds of the four measurements")->check(CLI::Range(1, 20));
  CLI11_PARSE(app, argc, argv);
  const std::size_t bytes = std::size_t(gb * double(1ull << 30)) / 4096 * 4096;
  std::printf("| round | pages | threads | seconds | GB/s |\n|---|---|---|---|---|\n");
  for (int r = 1; r <= repeat; ++r)
    for (bool huge : {false, true})
      for (int threads : {1, 2}) {
        const double s = touch(bytes, threads, huge);
        if (s < 0) {
          std::fprintf(stderr, "ishape_probe_memory: cannot map %.2f GB\n", gb);
          return 1;
        }
        std::printf("| %d | %s | %d | %.3f | %.2f |\n", r, huge ? "huge (madvise)" : "4 KB", threads, s, gb / s);
      }
  return 0;
}
