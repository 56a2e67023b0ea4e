#include "ishape/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "ishape/core/errors.h"

namespace ishape {

namespace {
[[noreturn]] void fail(const std::string& target, const char* what) {
  throw OutputError(target + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  temp_ = target_ + ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) fail(target_, "cannot create output");
  static thread_local char buffer[1 << 16];
  std::setvbuf(file_, buffer, _IOFBF, sizeof buffer);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(temp_.c_str());
  }
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (size && std::fwrite(data, 1, size, file_) != size) fail(target_, "write failed");
}

void AtomicFile::commit() {
  if (std::fflush(file_) != 0) fail(target_, "write failed");
  if (std::ferror(file_)) fail(target_, "write failed");
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    std::remove(temp_.c_str());
    fail(target_, "write failed");
  }
  file_ = nullptr;
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    std::remove(temp_.c_str());
    fail(target_, "cannot rename output into place");
  }
}

}  // namespace ishape
