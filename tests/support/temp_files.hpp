#pragma once
// Scratch folders and whole-tree comparisons for tests that write files.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/sha256.hpp"

namespace preylab::test_support {

// temp/<name>, emptied (not created: a test may want a folder that does not exist yet).
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Relative path -> bytes of every regular file below root.
inline std::map<std::string, std::string> tree_bytes(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file())
      files[std::filesystem::relative(entry.path(), root).generic_string()] =
          read_bytes(entry.path());
  }
  return files;
}

// SHA-256 over every regular file below root (relative path + bytes), in path order.
inline std::string tree_hash(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file())
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::string all;
  for (const std::filesystem::path& file : files)
    all += std::filesystem::relative(file, root).generic_string() + '\n' + read_bytes(file);
  return core::sha256_hex(all);
}

}  // namespace preylab::test_support
