// include/ishape/core/scratch_file.h
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace ishape {

// A temporary file for data that does not fit in memory: created in a directory (made if needed)
// and unlinked at once, so it goes with the process however that ends; read and written at offsets, from any
// thread. Throws OutputError naming the file when it cannot be created, written (full disk) or
// read back.
class ScratchFile {
 public:
  ScratchFile() = default;
  // `what` names the contents in messages ("the points' page file").
  ScratchFile(const std::string& dir, const std::string& what);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  bool is_open() const { return fd_ >= 0; }
  void write(const void* data, std::size_t bytes, std::uint64_t at);
  void read(void* data, std::size_t bytes, std::uint64_t at) const;

 private:
  int fd_ = -1;
  std::string name_, what_;
};

}  // namespace ishape
