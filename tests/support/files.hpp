#pragma once
// Reading a whole file in a test.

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

}  // namespace ipomdpc::support
