// include/ishape/core/errors.h
#pragma once
#include <stdexcept>
#include <string>

namespace ishape {

// A problem with what the user gave us (a file, its content, the point set it holds). The message
// names the problem only; the command line prefixes the file it came from.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writing an output failed (disk full, no permission). Nothing partial is left behind.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ishape
