// include/ishape/core/atomic_file.h
#pragma once
#include <cstdio>
#include <string>

namespace ishape {

// An output file that appears only when complete: writes go to a temporary file beside the
// target, commit() flushes and renames it into place, and destruction without commit() removes
// the temporary. A failed write (disk full) throws OutputError naming the target.
class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* stream() { return file_; }
  void write(const char* data, std::size_t size);
  void write(const std::string& s) { write(s.data(), s.size()); }
  void commit();

 private:
  std::string target_;
  std::string temp_;
  std::FILE* file_ = nullptr;
};

}  // namespace ishape
