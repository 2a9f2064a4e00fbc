// Paths a config file names: a relative one is taken against the folder of the file that named it.
#pragma once

#include <filesystem>
#include <string>

namespace isim {

// `path` made absolute and normal; a relative `path` is joined to `base_dir` first (to the
// working directory when `base_dir` is empty).
inline std::string ResolveAgainst(const std::string& path, const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal().string();
}

}  // namespace isim
