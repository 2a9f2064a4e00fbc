// InterceptSim's optional modules: shared libraries loaded at run time by the commands that need
// them, and only then, so that every other command starts without loading what they link
// (LibTorch, Open MPI, OpenCV's DNN module):
//   isim_torch  TorchScript policies and the method's network training (policy/torch_module.hpp)
//   isim_onnx   the learned target detector through OpenCV's DNN module (render/target_detector.hpp)
//   isim_gl     the OpenGL renderers, OSMesa and EGL: Mesa and LLVM (render/renderer.hpp)
//   isim_media  image files and H.264 streams: OpenCV's imgcodecs and videoio (render/image_files.hpp)
//   isim_mpi    the MPI transport of batch campaigns, loaded only under an MPI launcher
//
// A module NAME is the file libNAME.so, searched in this order:
//   1. $ISIM_MODULE_DIR, when set (and then only there);
//   2. the install's module folder, found from the folder of the executable or shared library
//      that holds this code (bin/, or the Python package's folder), so a moved install prefix
//      still works;
//   3. the build tree's lib/ folder (compiled in), when it exists;
//   4. the configured install module folder (compiled in).
// Each module exports `extern "C" const void* isim_module_NAME(const char* abi)`, which returns
// its entry point (a pointer to the module's interface object) when `abi` is the one it was
// built with (kModuleAbi), and null otherwise.
#pragma once

#include <string>
#include <vector>

namespace isim {

// The interface version of the modules; a module built for another one is refused.
extern const char* const kModuleAbi;

// The files libNAME.so is looked for at, in search order.
std::vector<std::string> ModuleCandidates(const std::string& name);

// Loads module `name` once per process (thread-safe; it is never unloaded) and returns its entry
// point. Throws std::runtime_error (a runtime failure, CLI exit code 1) naming the module, what it is needed for (`needed_for`, e.g.
// "TorchScript policies"), every file tried and the loader's message for each, or that the
// module found was built for another interface version.
const void* LoadModule(const std::string& name, const std::string& needed_for);

}  // namespace isim
