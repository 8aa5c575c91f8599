#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace undex::io {

namespace fs = std::filesystem;

namespace {

std::string errnoText() {
  return std::strerror(errno);
}

// A name unique within this process and visible as temporary ("." prefix, ".tmp" infix) so a
// crash leaves recognisable debris rather than something that looks like a result.
fs::path tempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name =
      fmt::format(".{}.tmp.{}.{}", path.filename().string(), getpid(), counter++);
  return path.parent_path() / name;
}

void fsyncPath(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string() + ": " + errnoText());
  const int rc = ::fsync(fd);
  const std::string error = rc != 0 ? errnoText() : std::string();
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync failed on " + path.string() + ": " + error);
}

}  // namespace

void writeFileAtomically(const fs::path& path,
                         const std::function<void(const fs::path& temp)>& produce) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path temp = tempPathFor(folder / path.filename());
  try {
    produce(temp);
    if (!fs::is_regular_file(temp)) throw std::runtime_error("no data was written");
    fsyncPath(temp, O_RDONLY);
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      throw std::runtime_error("rename failed: " + errnoText());
    }
    // Make the rename itself durable.
    fsyncPath(folder, O_RDONLY | O_DIRECTORY);
  } catch (const std::exception& error) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " + error.what());
  }
}

void writeTextAtomically(const fs::path& path, std::string_view text) {
  writeFileAtomically(path, [&](const fs::path& temp) {
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot create " + temp.string() + ": " + errnoText());
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const std::string error = n < 0 ? errnoText() : "short write";
        ::close(fd);
        throw std::runtime_error("write failed on " + temp.string() + ": " + error);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) throw std::runtime_error("close failed: " + errnoText());
  });
}

void ensureDirectory(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw std::runtime_error("cannot create directory " + dir.string() + ": " +
                             (error ? error.message() : std::string("not a directory")));
  }
}

}  // namespace undex::io
