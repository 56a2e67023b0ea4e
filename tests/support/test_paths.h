// tests/support/test_paths.h — where the tests find the shared data set and the ishape binary.
#pragma once
#include <string>

namespace ishape::test {

// The shared data folder: $ISHAPE_SHARED_DATA, else ../shared/data beside the source tree.
// Empty when it does not exist (tests that need it skip).
std::string shared_data_dir();

// Path of the built ishape command line.
std::string ishape_binary();

// A fresh empty temporary directory for one test, removed when the test process exits.
std::string temp_dir(const std::string& name);

}  // namespace ishape::test
