#include "base/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "base/error.h"

namespace pagc {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw Error(ErrorKind::BadFile,
              "cannot write '" + path + "': " + what + ": " + std::strerror(err));
}

}  // namespace

void write_file_atomic(const std::string& path, const void* data, std::size_t size) {
  if (path.empty()) throw Error(ErrorKind::InvalidArgument, "cannot write a file with an empty path");
  const std::filesystem::path p(path);
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw Error(ErrorKind::InvalidArgument, "cannot write '" + path + "': the path names a directory");
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::string tmp = (dir / ("." + name + ".tmp-XXXXXX")).string();

  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) {
    const int err = errno;
    fail(path, "cannot create a temporary file in '" + dir.string() + "'", err);
  }
  auto abandon = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };
  if (::fchmod(fd, 0644) != 0) abandon("cannot set permissions", errno);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd, bytes + done, size - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      abandon("write failed after " + std::to_string(done) + " of " + std::to_string(size) + " bytes",
              errno);
    }
    done += static_cast<std::size_t>(w);
  }
  // Delayed allocation can report ENOSPC only here.
  if (::fsync(fd) != 0) abandon("flush failed", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "close failed", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot rename the temporary file into place", err);
  }
}

void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  write_file_atomic(path, bytes.data(), bytes.size());
}

void write_file_atomic(const std::string& path, const std::string& text) {
  write_file_atomic(path, text.data(), text.size());
}

}  // namespace pagc
