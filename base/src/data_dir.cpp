#include "isim/base/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

#include "object_paths.hpp"

// Set by base/CMakeLists.txt: the source tree, the configured install data folder and the path
// from the install's bin folder to it.
#ifndef ISIM_BUILD_SOURCE_DIR
#error "ISIM_BUILD_SOURCE_DIR must be defined"
#endif
#ifndef ISIM_INSTALL_DATA_DIR
#error "ISIM_INSTALL_DATA_DIR must be defined"
#endif
#ifndef ISIM_DATA_DIR_FROM_BINDIR
#error "ISIM_DATA_DIR_FROM_BINDIR must be defined"
#endif

namespace isim {

namespace {

namespace fs = std::filesystem;
using internal::ExecutableDir;
using internal::IsDirectory;

std::string FindDataDir() {
  if (const char* env = std::getenv("ISIM_DATA_DIR"); env && *env) return env;
  if (const fs::path bin = ExecutableDir(); !bin.empty()) {
    const fs::path installed = (bin / ISIM_DATA_DIR_FROM_BINDIR).lexically_normal();
    if (IsDirectory(installed)) return installed.string();
  }
  if (IsDirectory(ISIM_BUILD_SOURCE_DIR)) return ISIM_BUILD_SOURCE_DIR;
  if (IsDirectory(ISIM_INSTALL_DATA_DIR)) return ISIM_INSTALL_DATA_DIR;
  return ISIM_BUILD_SOURCE_DIR;
}

}  // namespace

const std::string& DataDir() {
  static const std::string dir = FindDataDir();
  return dir;
}

}  // namespace isim
