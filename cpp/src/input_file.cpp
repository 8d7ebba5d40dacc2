#include "input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace graspopt::internal {
namespace {

std::string cannot_read(int err) { return std::string("cannot be read (") + std::strerror(err) + ")"; }

std::string too_large(std::uint64_t max_bytes, const std::string& expected) {
  return "is larger than " + std::to_string(max_bytes >> 20) + " MiB, expected " + expected;
}

void check_stat(const struct stat& st, std::uint64_t max_bytes, const std::string& expected) {
  if (S_ISDIR(st.st_mode)) throw InputFileError("is a directory, expected " + expected);
  if (!S_ISREG(st.st_mode)) throw InputFileError("is not a regular file, expected " + expected);
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) throw InputFileError(too_large(max_bytes, expected));
}

// An open file, closed when it goes out of scope.
struct OpenFile {
  int fd;
  explicit OpenFile(int f) : fd(f) {}
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile() { ::close(fd); }
};

// The file opened without waiting (O_NONBLOCK: a FIFO with no writer must not block), then checked.
int open_fd(const std::string& path, const std::string& expected) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputFileError("no such file");
    if (err == EISDIR) throw InputFileError("is a directory, expected " + expected);
    throw InputFileError(cannot_read(err));
  }
  return fd;
}

void check_open(const OpenFile& file, std::uint64_t max_bytes, const std::string& expected) {
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw InputFileError(cannot_read(errno));
  check_stat(st, max_bytes, expected);
}

}  // namespace

std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& expected) {
  const OpenFile file(open_fd(path, expected));
  check_open(file, max_bytes, expected);
  std::string text;
  char buf[65536];
  for (;;) {  // the size may change while reading: the cap holds for what is read
    const ssize_t got = ::read(file.fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputFileError(cannot_read(errno));
    }
    if (got == 0) break;
    text.append(buf, static_cast<size_t>(got));
    if (text.size() > max_bytes) throw InputFileError(too_large(max_bytes, expected));
  }
  return text;
}

void check_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& expected) {
  check_open(OpenFile(open_fd(path, expected)), max_bytes, expected);
}

}  // namespace graspopt::internal
