// Where the shipped data lives: the folder that holds scenarios/ (and scenarios/vehicles/),
// policy/networks/, policy/configs/ and reports/ (the isim_reports Python package), in the
// source tree's layout. Relative names a scenario cannot resolve beside itself (a vehicle file, a
// paper_nn network file) are looked up there, and the CLI finds its defaults and the report code
// there.
#pragma once

#include <string>

namespace isim {

// The data folder, decided once per process, first match:
//   1. $ISIM_DATA_DIR, if set and not empty (taken as given, not checked);
//   2. the installed data beside the running executable, <exe dir>/<bindir → datadir>/interceptsim
//      (e.g. <prefix>/bin/../share/interceptsim), if that folder exists: an installed
//      interceptsim, wherever the prefix was moved to;
//   3. the source tree this was built from, if it exists: the build tree's executables and tests;
//   4. the configured install prefix's data folder (CMAKE_INSTALL_FULL_DATADIR/interceptsim), if
//      it exists: an outside program linking the installed libraries;
//   5. otherwise the source tree's path (what is missing is then reported by the caller).
// Never throws.
const std::string& DataDir();

}  // namespace isim
