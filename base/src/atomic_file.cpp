#include "isim/base/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "isim/base/errors.hpp"
#include "isim/base/fault_point.hpp"

namespace isim {

namespace {

std::string Reason(int err) { return std::strerror(err); }

// Writes all of [p, p + n) to fd (retrying short writes and EINTR); 0 or the errno.
int WriteAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

// WriteAll, split in two around the fault point `point` when a test armed it.
int WriteAllWithFaultPoint(int fd, const std::string& text, const char* point) {
  const std::size_t first = fault::Armed(point) ? text.size() / 2 : text.size();
  if (const int e = WriteAll(fd, text.data(), first)) return e;
  fault::Hit(point);
  return WriteAll(fd, text.data() + first, text.size() - first);
}

std::string TemporaryFor(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = TemporaryFor(path_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path_ + ": cannot open for writing: " + Reason(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::Commit() {
  errno = 0;
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed" + (errno ? ": " + Reason(errno) : std::string()));
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed" + (errno ? ": " + Reason(errno) : std::string()));
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot rename the temporary file into place: " + Reason(errno));
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = TemporaryFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error(path + ": cannot open for writing: " + Reason(errno));
  int err = WriteAllWithFaultPoint(fd, text, "write");
  if (::close(fd) != 0 && !err) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + Reason(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place: " + Reason(err));
  }
}

bool IsAtomicTemporary(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at + 5 == name.size()) return false;
  return name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

AppendFile::AppendFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open for appending: " + Reason(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path_ + ": cannot open for appending: " + Reason(err));
  }
  size_ = st.st_size;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

AppendFile::AppendFile(AppendFile&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_), size_(o.size_) {
  o.fd_ = -1;
}

AppendFile& AppendFile::operator=(AppendFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

void AppendFile::Append(const std::string& text, const std::string& what) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": not open for appending");
  if (const int err = WriteAllWithFaultPoint(fd_, text, "append")) {
    // Cut a partly written append back off, so the file ends with a whole one.
    const bool cut = ::ftruncate(fd_, static_cast<off_t>(size_)) == 0;
    throw std::runtime_error(path_ + ": cannot append " + what + ": " + Reason(err) +
                             (cut ? std::string(" (the file is left as it was before it)")
                                  : " (and cannot cut the partial write back off: " + Reason(errno) + ")"));
  }
  size_ += static_cast<long long>(text.size());
}

void AppendFile::Close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw std::runtime_error(path_ + ": cannot write (on close): " + Reason(errno));
}

void EnsureDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
}

}  // namespace isim
