// Private to base/: where the running code is, and file-system probes that never throw (a name
// the file system cannot hold counts as not there).
#pragma once

#include <filesystem>

namespace isim::internal {

bool IsDirectory(const std::filesystem::path& p);
bool IsRegularFile(const std::filesystem::path& p);
// The running executable's folder (/proc/self/exe), empty if it cannot be read.
std::filesystem::path ExecutableDir();
// The folder of the executable or shared library this code was linked into (the interceptsim
// binary, a test, the Python package's _core module), empty if the loader cannot say.
std::filesystem::path OwnObjectDir();

}  // namespace isim::internal
