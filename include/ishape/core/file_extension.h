// include/ishape/core/file_extension.h
#pragma once
#include <algorithm>
#include <string>

namespace ishape {

// The extension of the file name in `path`, with its dot, lower-cased ("" when there is none):
// every reader and writer is chosen by it.
inline std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace ishape
