#include "trajsim/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace trajsim::sim {

Result<std::string> read_input_file(const std::string& path, std::size_t max_bytes, const std::string& what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) return Error{path + ": no such file (the " + what + ")"};
    return Error{path + ": cannot read the " + what + " (" + std::strerror(err) + ")"};
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Error{path + ": cannot read the " + what + " (" + std::strerror(errno) + ")"};
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    return Error{path + ": is " + std::string(kind) + ", not a " + what};
  }
  const auto limit_text = [&] { return std::to_string(max_bytes >> 20) + " MiB"; };
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    return Error{path + ": " + std::to_string(st.st_size) + " bytes, more than a " + what + " can be (" + limit_text() +
                 ")"};
  }
  // a regular file: reads do not block (O_NONBLOCK has no effect on them)
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error{path + ": cannot read the " + what + " (" + std::strerror(errno) + ")"};
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    // the file may grow while it is read: the limit holds for what is read too
    if (text.size() > max_bytes) return Error{path + ": more than a " + what + " can be (" + limit_text() + ")"};
  }
  return text;
}

}  // namespace trajsim::sim
