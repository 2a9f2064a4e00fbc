// Private: constructors of the concrete renderers. A back-end that was not compiled in throws
// std::runtime_error saying so.
#pragma once

#include <memory>

#include "isim/render/renderer.hpp"

namespace isim::render {

std::unique_ptr<Renderer> CreateOsmesaRenderer(const CameraConfig& camera, const SceneConfig& scene);
std::unique_ptr<Renderer> CreateEglRenderer(const CameraConfig& camera, const SceneConfig& scene);
std::unique_ptr<Renderer> CreateNullRenderer(const CameraConfig& camera, const SceneConfig& scene);

// Which GL back-end made its context current last on this thread (switching needs a real
// make-current on both sides: OSMesa and EGL share Mesa's dispatch).
const void*& CurrentGlOwner();

}  // namespace isim::render
