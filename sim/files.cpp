#include "sim/files.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace preylab::sim {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  fs::path temporary = path;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot write " + temporary.string());
    out << bytes;
    if (!out)
      throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace preylab::sim
