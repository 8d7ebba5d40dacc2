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

// The file opened without waiting (O_NONBLOCK: a FIFO with no writer must not block) and checked.
int open_checked(const std::string& path, std::uint64_t max_bytes, const std::string& expected) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputFileError("no such file");
    if (err == EISDIR) throw InputFileError("is a directory, expected " + expected);
    throw InputFileError(cannot_read(err));
  }
  struct stat st {};
  try {
    if (::fstat(fd, &st) != 0) throw InputFileError(cannot_read(errno));
    check_stat(st, max_bytes, expected);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

}  // namespace

std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const std::string& expected) {
  const int fd = open_checked(path, max_bytes, expected);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::string text;
  char buf[65536];
  for (;;) {  // the size may change while reading: the cap holds for what is read
    const ssize_t got = ::read(fd, buf, sizeof buf);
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
  ::close(open_checked(path, max_bytes, expected));
}

}  // namespace graspopt::internal
