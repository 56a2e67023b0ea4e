#include "ishape/core/scratch_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "ishape/core/errors.h"

namespace ishape {

ScratchFile::ScratchFile(const std::string& dir, const std::string& what) : what_(what) {
  const std::string parent = dir.empty() ? std::string("/tmp") : dir;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);  // a new --work-dir (an error shows below)
  std::string name = parent + "/ishape-scratch-XXXXXX";
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) throw OutputError(name + ": cannot create " + what + ": " + std::strerror(errno));
  ::unlink(name.c_str());
  name_ = name;
}

ScratchFile::~ScratchFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ScratchFile::write(const void* data, std::size_t bytes, std::uint64_t at) {
  for (std::size_t done = 0; done < bytes;) {
    const ssize_t n = ::pwrite(fd_, static_cast<const char*>(data) + done, bytes - done, off_t(at + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(name_ + ": cannot write " + what_ + " (disk full?): " + std::strerror(errno));
    done += std::size_t(n);
  }
}

void ScratchFile::read(void* data, std::size_t bytes, std::uint64_t at) const {
  for (std::size_t done = 0; done < bytes;) {
    const ssize_t n = ::pread(fd_, static_cast<char*>(data) + done, bytes - done, off_t(at + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(name_ + ": cannot read " + what_ + " back: " + std::strerror(errno));
    done += std::size_t(n);
  }
}

}  // namespace ishape
