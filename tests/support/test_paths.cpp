#include "test_paths.h"

#include <cstdlib>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace ishape::test {

std::string shared_data_dir() {
  const char* env = std::getenv("ISHAPE_SHARED_DATA");
  const std::string dir = env ? env : ISHAPE_DEFAULT_SHARED_DATA;
  return std::filesystem::is_directory(dir) ? dir : "";
}

std::string ishape_binary() { return ISHAPE_BINARY; }

std::string temp_dir(const std::string& name) {
  // One per process and name: ctest runs tests in parallel processes. Removed when the process
  // ends normally (a crashed test leaves its files to look at).
  struct Created {
    std::vector<std::filesystem::path> dirs;
    ~Created() {
      for (const auto& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static Created created;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ishape_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (std::find(created.dirs.begin(), created.dirs.end(), dir) == created.dirs.end()) created.dirs.push_back(dir);
  return dir.string();
}

}  // namespace ishape::test
