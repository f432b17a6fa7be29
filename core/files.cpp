#include "core/files.hpp"

#include <atomic>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace preylab::core {

namespace fs = std::filesystem;

namespace {

// Creates a temporary file beside `path` that no other writer uses, returns its descriptor.
// Several writers may write the same file at once: the shards of a Slurm job array write the
// instances they share (OUT/sim/instances/ holds one per probability and replicate, a shard
// holds whole blocks of one setup and replicate, so every colony size's shard needs the same
// instance). With one shared "path.partial" the second writer truncated the first one's file and
// then found it renamed away ("cannot rename: No such file or directory", exit 3), and a reader
// could see the first rename publish a file still being rewritten. The process id and a counter
// make the name unique on one machine; O_EXCL makes a clash on a shared file system (same pid on
// another node) or with a crashed run's leftover pick the next name instead.
int create_unique_temporary(const fs::path& path, fs::path& temporary) {
  static std::atomic<unsigned long> counter{0};
  for (int attempt = 0; attempt < 1000; ++attempt) {
    temporary = path;
    temporary += ".partial-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
    // 0666 before the umask: the same permissions as a file written directly.
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST)
      return fd;
  }
  errno = EEXIST;
  return -1;
}

bool write_all(int fd, std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    written += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  if (path.has_parent_path())
    fs::create_directories(path.parent_path());
  replace_file_atomically(path, bytes);
}

void replace_file_atomically(const fs::path& path, std::string_view bytes) {
  fs::path temporary;
  // std::error_code's message, not strerror: threads write files at the same time.
  const auto reason = [](int number) { return std::error_code(number, std::generic_category()); };
  const int fd = create_unique_temporary(path, temporary);
  if (fd < 0)
    throw std::runtime_error("cannot write " + temporary.string() + ": " + reason(errno).message());
  int failure = write_all(fd, bytes) ? 0 : (errno != 0 ? errno : EIO);
  if (::close(fd) != 0 && failure == 0)
    failure = errno;
  std::error_code error;
  if (failure != 0) {
    fs::remove(temporary, error);
    throw std::runtime_error("cannot write " + temporary.string() + ": " +
                             reason(failure).message());
  }
  fs::rename(temporary, path, error);
  if (error) {
    const std::string message = error.message();
    fs::remove(temporary, error);  // a failed write leaves nothing behind
    throw std::runtime_error("cannot write " + path.string() + ": " + message);
  }
}

bool write_through_temporary(const fs::path& path,
                             const std::function<bool(const fs::path& temporary)>& write) {
  fs::path temporary;
  const int fd = create_unique_temporary(path, temporary);
  if (fd < 0)
    return false;
  std::error_code error;
  if (::close(fd) != 0 || !write(temporary)) {
    fs::remove(temporary, error);
    return false;
  }
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);  // a failed write leaves nothing behind
    return false;
  }
  return true;
}

namespace {

// ".partial-<digits>-<digits>" at the end of the name: what create_unique_temporary makes.
bool is_temporary_name(const std::string& name) {
  const auto at = name.rfind(".partial-");
  if (at == std::string::npos)
    return false;
  const std::string tail = name.substr(at + 9);
  const auto dash = tail.find('-');
  const auto all_digits = [](const std::string& text) {
    return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  };
  return dash != std::string::npos && all_digits(tail.substr(0, dash)) &&
         all_digits(tail.substr(dash + 1));
}

}  // namespace

std::size_t remove_leftover_temporaries(const fs::path& folder) {
  std::error_code error;
  std::vector<fs::path> leftovers;
  for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end;
       it.increment(error)) {
    if (it->is_regular_file(error) && is_temporary_name(it->path().filename().string()))
      leftovers.push_back(it->path());
  }
  std::size_t removed = 0;
  for (const fs::path& path : leftovers)
    removed += fs::remove(path, error) ? 1 : 0;
  return removed;
}

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace preylab::core
