#include "gl_meshes.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace isim::render::gl {

namespace {

// Appends the triangle a, b, c with the vertex normals na, nb, nc.
void AddTri(std::vector<Vertex>* v, const Eigen::Vector3f& a, const Eigen::Vector3f& na,
            const Eigen::Vector3f& b, const Eigen::Vector3f& nb, const Eigen::Vector3f& c,
            const Eigen::Vector3f& nc) {
  v->push_back({a.x(), a.y(), a.z(), na.x(), na.y(), na.z()});
  v->push_back({b.x(), b.y(), b.z(), nb.x(), nb.y(), nb.z()});
  v->push_back({c.x(), c.y(), c.z(), nc.x(), nc.y(), nc.z()});
}

// Unit cylinder: radius 1, from z = 0 up to z = -1, with a top cap.
void Cylinder(std::vector<Vertex>* v, int n) {
  const Eigen::Vector3f up(0, 0, -1);
  for (int i = 0; i < n; ++i) {
    const float a0 = 2.0f * float(M_PI) * i / n, a1 = 2.0f * float(M_PI) * (i + 1) / n;
    const Eigen::Vector3f n0(std::cos(a0), std::sin(a0), 0), n1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f b0 = n0, b1 = n1, t0 = n0 + up, t1 = n1 + up;
    AddTri(v, b0, n0, b1, n1, t1, n1);
    AddTri(v, b0, n0, t1, n1, t0, n0);
    AddTri(v, up, up, t0, up, t1, up);
  }
}

// Unit cone: base radius 1 at z = 0, apex at z = -1.
void Cone(std::vector<Vertex>* v, int n) {
  const Eigen::Vector3f apex(0, 0, -1);
  for (int i = 0; i < n; ++i) {
    const float a0 = 2.0f * float(M_PI) * i / n, a1 = 2.0f * float(M_PI) * (i + 1) / n;
    const float am = 0.5f * (a0 + a1);
    const Eigen::Vector3f b0(std::cos(a0), std::sin(a0), 0), b1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f n0 = Eigen::Vector3f(b0.x(), b0.y(), -1).normalized();
    const Eigen::Vector3f n1 = Eigen::Vector3f(b1.x(), b1.y(), -1).normalized();
    const Eigen::Vector3f nm = Eigen::Vector3f(std::cos(am), std::sin(am), -1).normalized();
    AddTri(v, b0, n0, b1, n1, apex, nm);
    const Eigen::Vector3f down(0, 0, 1), centre(0, 0, 0);
    AddTri(v, centre, down, b1, down, b0, down);
  }
}

// Unit sphere centred at the origin.
void Sphere(std::vector<Vertex>* v, int n_lon, int n_lat) {
  auto at = [](float lon, float lat) {
    return Eigen::Vector3f(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                           std::sin(lat));
  };
  for (int i = 0; i < n_lon; ++i) {
    for (int j = 0; j < n_lat; ++j) {
      const float lo0 = 2.0f * float(M_PI) * i / n_lon, lo1 = 2.0f * float(M_PI) * (i + 1) / n_lon;
      const float la0 = float(M_PI) * (j / float(n_lat) - 0.5f);
      const float la1 = float(M_PI) * ((j + 1) / float(n_lat) - 0.5f);
      const Eigen::Vector3f a = at(lo0, la0), b = at(lo1, la0), c = at(lo1, la1), d = at(lo0, la1);
      AddTri(v, a, a, b, b, c, c);
      AddTri(v, a, a, c, c, d, d);
    }
  }
}

// Unit box: x and y in [-1/2, 1/2], from z = 0 up to z = -1, flat-shaded faces.
void Box(std::vector<Vertex>* v) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const float side : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n(axis) = side;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      Eigen::Vector3f c[4];
      const float s1[4] = {-1, 1, 1, -1}, s2[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        c[k](axis) = side;
        c[k](a1) = s1[k];
        c[k](a2) = s2[k];
        // [-1, 1]^3 to the unit box standing on z = 0.
        c[k] = Eigen::Vector3f(0.5f * c[k].x(), 0.5f * c[k].y(), -0.5f * (c[k].z() + 1.0f));
      }
      // The box's z is flipped (z' = -z/2 - 1/2), which mirrors the faces: flip the normal's z.
      const Eigen::Vector3f nn(n.x(), n.y(), -n.z());
      AddTri(v, c[0], nn, c[1], nn, c[2], nn);
      AddTri(v, c[0], nn, c[2], nn, c[3], nn);
    }
  }
}

// A wire's tube: `sides` faces around each straight piece between consecutive centre-line
// points, radius r, positions relative to points[0], smooth normals around each piece.
void WireTube(std::vector<Vertex>* v, const std::vector<Eigen::Vector3d>& points, double r, int sides) {
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const Eigen::Vector3d a = points[k] - points[0], b = points[k + 1] - points[0];
    const Eigen::Vector3d axis = (b - a).normalized();
    const Eigen::Vector3d any = std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d u = axis.cross(any).normalized(), w = axis.cross(u);
    for (int i = 0; i < sides; ++i) {
      const double t0 = 2.0 * M_PI * i / sides, t1 = 2.0 * M_PI * (i + 1) / sides;
      const Eigen::Vector3d n0 = std::cos(t0) * u + std::sin(t0) * w, n1 = std::cos(t1) * u + std::sin(t1) * w;
      const Eigen::Vector3f fn0 = ToF(n0), fn1 = ToF(n1);
      const Eigen::Vector3f a0 = ToF(a + r * n0), a1 = ToF(a + r * n1), b0 = ToF(b + r * n0), b1 = ToF(b + r * n1);
      AddTri(v, a0, fn0, a1, fn1, b1, fn1);
      AddTri(v, a0, fn0, b1, fn1, b0, fn0);
    }
  }
}

}  // namespace

SceneMeshes BuildSceneMeshes(const std::vector<DistractorConfig>& distractors) {
  SceneMeshes meshes;
  // The unit meshes, back to back in one vertex buffer.
  std::vector<Vertex> cyl, cone, sph, box;
  Cylinder(&cyl, 20);
  Cone(&cone, 20);
  Sphere(&sph, 24, 12);
  Box(&box);
  std::vector<Vertex>& all = meshes.vertices;
  const int cyl_first = 0;
  all.insert(all.end(), cyl.begin(), cyl.end());
  const int cone_first = static_cast<int>(all.size());
  all.insert(all.end(), cone.begin(), cone.end());
  const int sph_first = static_cast<int>(all.size());
  all.insert(all.end(), sph.begin(), sph.end());
  const int box_first = static_cast<int>(all.size());
  all.insert(all.end(), box.begin(), box.end());
  meshes.cyl_first = cyl_first;
  meshes.cyl_count = static_cast<int>(cyl.size());
  meshes.sph_first = sph_first;
  meshes.sph_count = static_cast<int>(sph.size());
  for (const DistractorConfig& d : distractors) {
    MeshObject o;
    if (d.kind == "pole" || d.kind == "tree") {
      o.first_vertex = cyl_first;
      o.vertex_count = static_cast<int>(cyl.size());
      o.translation_W = d.base_W_m;
      o.scale = {d.radius_m, d.radius_m, d.height_m};
      o.rgb = ToF(d.kind == "tree" ? d.trunk_rgb : d.rgb);
      o.bound_centre_W = o.translation_W - Eigen::Vector3d(0, 0, 0.5 * o.scale.z());
      o.bound_radius_m = std::hypot(o.scale.x(), 0.5 * o.scale.z());
      meshes.objects.push_back(o);
    }
    if (d.kind == "tree") {
      o.first_vertex = cone_first;
      o.vertex_count = static_cast<int>(cone.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, 0.3 * d.height_m);
      o.scale = {d.canopy_radius_m, d.canopy_radius_m, 0.7 * d.height_m};
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = o.translation_W - Eigen::Vector3d(0, 0, 0.5 * o.scale.z());
      o.bound_radius_m = std::hypot(o.scale.x(), 0.5 * o.scale.z());
      meshes.objects.push_back(o);
    }
    if (d.kind == "sphere") {
      o.first_vertex = sph_first;
      o.vertex_count = static_cast<int>(sph.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, d.height_m - d.radius_m);
      o.scale = Eigen::Vector3d::Constant(d.radius_m);
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = o.translation_W;
      o.bound_radius_m = d.radius_m;
      meshes.objects.push_back(o);
    }
    if (d.kind == "box") {
      o.first_vertex = box_first;
      o.vertex_count = static_cast<int>(box.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, d.height_m - d.size_m.z());
      o.scale = d.size_m;
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = o.translation_W - Eigen::Vector3d(0, 0, 0.5 * d.size_m.z());
      o.bound_radius_m = 0.5 * d.size_m.norm();
      meshes.objects.push_back(o);
    }
    if (d.kind == "wire") {
      // Its own vertices, after the unit meshes, placed at the wire's first point.
      const std::vector<Eigen::Vector3d> p = WirePoints(d);
      o.first_vertex = static_cast<int>(all.size());
      WireTube(&all, p, d.radius_m, 8);
      o.vertex_count = static_cast<int>(all.size()) - o.first_vertex;
      o.translation_W = p.front();
      o.scale = Eigen::Vector3d::Ones();
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = 0.5 * (p.front() + p.back());
      o.bound_radius_m = 0.5 * (p.back() - p.front()).norm() + d.sag_m + d.radius_m;
      meshes.objects.push_back(o);
    }
  }
  return meshes;
}

}  // namespace isim::render::gl
