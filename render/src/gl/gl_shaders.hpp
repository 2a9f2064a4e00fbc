// Private: the scene drawer's GLSL 3.30 core programs (sky, ground, distractor meshes, balloon)
// and their compilation. Needs a current context whose entry points are in the Api.
#pragma once

#include "gl_api.hpp"
#include "isim/render/scene.hpp"

namespace isim::render::gl {

// The program objects the scene drawer draws with.
struct ScenePrograms {
  unsigned sky = 0, ground = 0, ground_fog = 0, mesh = 0, balloon = 0;
};

// Compiles and links one program; throws std::runtime_error with the GL log, naming `name`.
unsigned BuildProgram(const Api* api, const char* vs, const char* fs, const char* name);

// Builds the five programs in the order sky, ground, ground (fog), mesh, balloon, the ground
// shader specialised for `ground`'s pattern. Throws as BuildProgram.
ScenePrograms BuildScenePrograms(const Api* api, const GroundConfig& ground);

}  // namespace isim::render::gl
