// Private: the scene drawer's static meshes, built on the CPU once per renderer: unit cylinder,
// cone and sphere, and the placed, coloured objects the distractors are made of.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "isim/render/scene.hpp"

namespace isim::render::gl {

// Position + normal of one vertex; meshes are non-indexed triangles. Up is -z (NED).
using Vertex = std::array<float, 6>;

// Double to float, for vertex data and uniforms.
inline Eigen::Vector3f ToF(const Eigen::Vector3d& v) { return v.cast<float>(); }

// One unit mesh drawn scaled, translated and coloured: a part of a distractor.
struct MeshObject {
  int first_vertex = 0;
  int vertex_count = 0;
  Eigen::Vector3d translation_W = Eigen::Vector3d::Zero();  // NED, m
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();          // per axis
  Eigen::Vector3f rgb = Eigen::Vector3f::Ones();
  Eigen::Vector3d bound_centre_W = Eigen::Vector3d::Zero();  // bounding sphere, NED, m
  double bound_radius_m = 0.0;
};

// The content of the mesh vertex buffer (cylinder, cone, sphere, box in that order) and the objects
// drawn from it.
struct SceneMeshes {
  std::vector<Vertex> vertices;
  std::vector<MeshObject> objects;  // one per distractor part
  int cyl_first = 0, cyl_count = 0, sph_first = 0, sph_count = 0;  // unit meshes for markers
};

// Builds the unit meshes and one object per part of each distractor ("pole": a cylinder;
// "tree": a cylinder trunk and a cone canopy; "sphere": a sphere; "box": a box; "wire": its own
// tube mesh, appended after the unit meshes, drawn at scale 1).
SceneMeshes BuildSceneMeshes(const std::vector<DistractorConfig>& distractors);

}  // namespace isim::render::gl
