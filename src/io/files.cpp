// Whole-file reads and atomic writes (POSIX: a temporary file in the target's directory, fsync,
// rename, fsync of the directory).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "internal.hpp"

namespace vigil::io {

namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

/// Closes a descriptor on scope exit and removes the temporary file unless it was committed.
class TempFile {
 public:
  TempFile(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  /// Closes the descriptor; false (errno set) if close failed.
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }
  void commit() { committed_ = true; }

 private:
  int fd_;
  std::filesystem::path path_;
  bool committed_ = false;
};

}  // namespace

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  const auto fail = [&](const std::string& what, int err) {
    throw std::runtime_error(path.string() + ": " + what + ": " + errno_text(err));
  };
  if (path.filename().empty())
    throw std::runtime_error(path.string() + ": not a file name (it names a directory)");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";

  // A name that no other writer (thread or process) picks: pid, a counter and the clock.
  static std::atomic<unsigned long> counter{0};
  int fd = -1;
  std::filesystem::path temp;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "." + std::string.
    std::string name(1, '.');
    name += path.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter++);
    name += '-';
    name += std::to_string(stamp % 1000000);
    temp = dir / name;
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail("cannot create a temporary file in " + dir.string(), errno);
  }
  if (fd < 0) fail("cannot create a temporary file in " + dir.string(), EEXIST);
  TempFile file(fd, temp);

  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(file.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(file.fd()) != 0) fail("cannot flush to disk", errno);
  if (!file.close()) fail("cannot close", errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file", errno);
  file.commit();
  // Make the rename itself durable (best effort: some file systems refuse to fsync a directory).
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string() + ": cannot read: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read: " + errno_text(errno));
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read: " + errno_text(errno));
  return out.str();
}

}  // namespace vigil::io
