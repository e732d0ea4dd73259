#pragma once
// Reading a whole file in a test, and comparing output with an expected file.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ipomdpc::support {

/// A file's whole content ("" when unreadable).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A test's output `got` against the expected file of `input` (its extension replaced by
/// ".expected"), or with IPOMDPC_UPDATE_GOLDENS set written there (review the diff). Returns
/// false when it wrote the file.
inline bool ExpectAsRecorded(const std::filesystem::path& input, const std::string& got) {
  std::filesystem::path expected = input;
  expected.replace_extension(".expected");
  if (std::getenv("IPOMDPC_UPDATE_GOLDENS") != nullptr) {
    std::ofstream(expected, std::ios::binary) << got;
    return false;
  }
  EXPECT_TRUE(std::filesystem::exists(expected)) << "missing " << expected;
  EXPECT_EQ(got, ReadFile(expected));
  return true;
}

}  // namespace ipomdpc::support
