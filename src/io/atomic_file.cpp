#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fhdrl {
namespace {

std::string errno_text() { return std::strerror(errno); }

// Writes everything, retrying on short writes and EINTR.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& bytes) {
  if (path.empty()) throw FileError(path, "cannot write a file with an empty path");
  // mkstemp in the target's own directory: a temp file elsewhere could sit on another file
  // system, where rename is not atomic (or fails with EXDEV).
  std::vector<char> tmpl(path.begin(), path.end());
  const std::string suffix = ".tmp.XXXXXX";
  tmpl.insert(tmpl.end(), suffix.begin(), suffix.end());
  tmpl.push_back('\0');
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw FileError(path, "cannot create a temporary file beside it: " + errno_text());
  const std::string tmp_path(tmpl.data());

  const bool written = write_all(fd, bytes.data(), bytes.size());
  const int write_errno = errno;
  // mkstemp creates 0600; keep the mode of the file being replaced, else the common 0644
  // (reading the umask would mean changing it, which races with other threads).
  struct stat existing {};
  ::fchmod(fd, ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0644);
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    ::unlink(tmp_path.c_str());
    errno = written ? errno : write_errno;
    throw FileError(path, "cannot write: " + errno_text());
  }
  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp_path.c_str());
    throw FileError(path, "cannot replace: " + why);
  }
}

std::string read_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw FileError(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open for reading: " + errno_text());
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw FileError(path, "read failed");
  return os.str();
}

}  // namespace fhdrl
