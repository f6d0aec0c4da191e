// File reading and atomic saving over POSIX calls.
#include "spbd/storage/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace spbd::storage {
namespace {

std::string why() { return std::strerror(errno); }

ReadResult fail(std::string message) { return {std::nullopt, std::move(message)}; }

std::optional<std::string> read_fd(int fd, size_t max_bytes) {
  std::string out;
  char buf[1 << 16];
  while (true) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::nullopt;
    if (n == 0) return out;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > max_bytes) return std::nullopt;
  }
}

}  // namespace

ReadResult read_file(const std::string& path, size_t max_bytes) {
  std::string too_large = "cannot read '" + path + "': it is larger than " + std::to_string(max_bytes >> 20) + " MiB";
  if (path == "-") {
    auto text = read_fd(0, max_bytes);
    return text ? ReadResult{text, ""} : fail("cannot read standard input: " + why());
  }
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail("cannot read '" + path + "': " + why());
  struct stat st {};
  if (::fstat(fd, &st) != 0) return ::close(fd), fail("cannot read '" + path + "': " + why());
  if (S_ISDIR(st.st_mode)) return ::close(fd), fail("cannot read '" + path + "': it is a folder, not a file");
  if (S_ISREG(st.st_mode) && static_cast<size_t>(st.st_size) > max_bytes) return ::close(fd), fail(too_large);
  errno = 0;
  auto text = read_fd(fd, max_bytes);
  int saved = errno;
  ::close(fd);
  if (!text) return fail(saved ? "cannot read '" + path + "': " + std::strerror(saved) : too_large);
  return {std::move(text), ""};
}

namespace {

std::string folder_of(const std::string& path) {
  size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool write_all(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// What any program's new file gets: 0666 less the umask (mkstemp's own is 0600).
mode_t new_file_mode() {
  mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

std::string save_atomically(const std::string& path, const std::string& text) {
  std::string tmp = folder_of(path) + "/." + base_of(path) + ".spbd-XXXXXX";
  int fd = ::mkstemp(tmp.data());
  if (fd < 0) return "cannot save '" + path + "': cannot create a temporary file beside it: " + why();
  struct stat st {};
  bool ok = write_all(fd, text);
  if (ok) ok = ::fchmod(fd, ::stat(path.c_str(), &st) == 0 ? st.st_mode & 07777 : new_file_mode()) == 0;
  ok = ok && ::fsync(fd) == 0;
  std::string error = ok ? "" : "cannot save '" + path + "': " + why();
  if (::close(fd) != 0 && error.empty()) error = "cannot save '" + path + "': " + why();
  if (error.empty() && ::rename(tmp.c_str(), path.c_str()) != 0) error = "cannot save '" + path + "': " + why();
  if (!error.empty()) ::unlink(tmp.c_str());
  return error;
}

}  // namespace spbd::storage
