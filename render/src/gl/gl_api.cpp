// Loading of the OpenGL entry points declared in gl_api.hpp through a back-end's GetProcAddress.
#include "gl_api.hpp"

#include <stdexcept>

namespace isim::render::gl {

void LoadApi(ProcLoader loader, const std::string& backend, Api* api) {
#define ISIM_GL_LOAD(ret, name, params)                                                       \
  api->name = reinterpret_cast<ret(APIENTRY*) params>(loader("gl" #name));                     \
  if (api->name == nullptr)                                                                   \
    throw std::runtime_error(backend + ": OpenGL entry point gl" #name " not found");
  ISIM_GL_FUNCTIONS(ISIM_GL_LOAD)
#undef ISIM_GL_LOAD
}

}  // namespace isim::render::gl
