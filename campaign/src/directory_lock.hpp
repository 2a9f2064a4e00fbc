// The output directory's lock (private to campaign/).
#pragma once

#include <string>

namespace isim::campaign {

// An exclusive lock on the output directory for one batch (flock on the directory itself; the
// kernel drops it when the process ends, however it ends). A second batch on the same DIR,
// --resume or not, stops with InputError instead of mixing its rows into the first's. Where the
// file system cannot lock (some network file systems), the batch goes on unguarded, saying so.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace isim::campaign
