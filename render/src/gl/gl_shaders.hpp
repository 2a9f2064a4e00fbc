// Private: the scene drawer's GLSL 3.30 core programs (sky, ground, distractor meshes, balloon)
// and their compilation. Needs a current context whose entry points are in the Api.
#pragma once

#include "gl_api.hpp"
#include "isim/render/scene.hpp"

namespace isim::render::gl {

// The program objects the scene drawer draws with.
struct ScenePrograms {
  unsigned sky = 0, ground = 0, ground_fog = 0, mesh = 0, balloon = 0;
  unsigned shadow = 0;  // scene.shadows: the depth pass from the sun (0: none)
};

// Compiles and links one program; throws std::runtime_error with the GL log, naming `name`.
unsigned BuildProgram(const Api* api, const char* vs, const char* fs, const char* name);

// Builds the five programs in the order sky, ground, ground (fog), mesh, balloon, specialised
// for the scene: the ground's pattern, the sky model, haze, clouds and multisampling (the
// default scene builds exactly the programs it did before these existed). Throws as BuildProgram.
ScenePrograms BuildScenePrograms(const Api* api, const SceneConfig& scene);

}  // namespace isim::render::gl
