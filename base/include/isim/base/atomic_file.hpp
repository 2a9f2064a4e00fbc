// Result files are written whole or not at all: content goes to a temporary file beside the
// target and is renamed over it on Commit(); an uncommitted file is removed.
#pragma once

#include <fstream>
#include <string>

namespace isim {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, checks for write errors (throws std::runtime_error) and renames into place.
  void Commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically.
void WriteFileAtomic(const std::string& path, const std::string& text);

// Creates `dir` (and parents); throws InputError if it exists as a non-directory.
void EnsureDirectory(const std::string& dir);

}  // namespace isim
