// Result files are written whole or not at all: content goes to a temporary file beside the
// target and is renamed over it on Commit(); an uncommitted file is removed. Appends to a log
// (AppendFile) are whole too: one write each, cut back when it fails. Every failure throws
// std::runtime_error naming the file and the system's reason ("No space left on device").
// Whole means whole after the process dies however it dies (kill -9, a crash); the files are
// not fsync'ed, so a power cut may still lose recent writes.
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

// Writes `text` to `path` atomically (a temporary `path`.tmp.PID, renamed over `path`).
void WriteFileAtomic(const std::string& path, const std::string& text);

// Whether `name` is a temporary file of AtomicFile / WriteFileAtomic (`*.tmp.<digits>`): what a
// process that died while writing leaves behind.
bool IsAtomicTemporary(const std::string& name);

// A file only ever appended to, each Append whole or not at all: one write(2) of the whole
// text (the file opened O_APPEND), and a failed or short write is cut back (ftruncate) to the
// end of the last whole append before it throws, so the file ends with a whole append however
// a write fails. A process killed during a write may still leave part of its last append.
class AppendFile {
 public:
  // Opens `path` for appending (creating it if missing); throws std::runtime_error.
  explicit AppendFile(std::string path);
  ~AppendFile();
  AppendFile(AppendFile&& o) noexcept;
  AppendFile& operator=(AppendFile&& o) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Appends `text`; `what` names it in the error ("the row of run 7").
  void Append(const std::string& text, const std::string& what);
  // Closes the file, checking for errors.
  void Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long long size_ = 0;  // the end of the last whole append
};

// Creates `dir` (and parents); throws InputError if it exists as a non-directory.
void EnsureDirectory(const std::string& dir);

}  // namespace isim
