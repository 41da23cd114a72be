#include "kosmodyn/sim/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace kosmodyn::sim {

std::filesystem::path temporary_path_for(const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  return tmp;
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  const std::filesystem::path tmp = temporary_path_for(file);
  auto fail = [&](const std::string& what, int err) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + file.string() + ": " + what + " (" + std::strerror(err) + ")");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp.string(), errno);
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("writing " + tmp.string() + " failed", err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    fail("flushing " + tmp.string() + " failed", err);
  }
  if (::close(fd) != 0) fail("closing " + tmp.string() + " failed", errno);
  if (::rename(tmp.c_str(), file.c_str()) != 0) fail("renaming " + tmp.string() + " failed", errno);
}

}  // namespace kosmodyn::sim
