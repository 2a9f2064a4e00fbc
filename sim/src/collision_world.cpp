#include "isim/sim/collision_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vector>

#include <Eigen/Geometry>
#include <btBulletCollisionCommon.h>

namespace isim::sim {

namespace {

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

constexpr double kMargin = 1e-3;  // m

// Bullet's default pools (4096 manifolds and algorithms, several MB zeroed per world) are for
// dynamics worlds; a handful of queries per interval needs a few (the pools grow on demand).
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 8;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 8;
  return info;
}

// A world of its own (configuration, dispatcher, broadphase and objects).
struct BtWorld {
  btDefaultCollisionConfiguration config{SmallPools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<std::string> names;

  ~BtWorld() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
  }
  void Add(const std::string& name, std::unique_ptr<btCollisionShape> shape, const btTransform& pose) {
    // Bullet's default 4 cm margin rounds (cylinder) or inflates (cone) the shapes; 1 mm keeps
    // GJK robust. A sphere's margin is its radius (exact).
    if (shape->getShapeType() != SPHERE_SHAPE_PROXYTYPE) shape->setMargin(kMargin);
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(pose);
    obj->setUserIndex(static_cast<int>(names.size()));
    world.addCollisionObject(obj.get());
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
    names.push_back(name);
  }

  // Sweep of `cast` from a to b: the closest hit.
  std::optional<CollisionWorld::Contact> Sweep(const btSphereShape& cast, const Eigen::Vector3d& a,
                                               const Eigen::Vector3d& b) const {
    if (objects.empty()) return std::nullopt;
    if ((b - a).squaredNorm() < 1e-24) return Overlap(cast, a);
    btTransform from, to;
    from.setIdentity();
    to.setIdentity();
    from.setOrigin(Bt(a));
    to.setOrigin(Bt(b));
    btCollisionWorld::ClosestConvexResultCallback cb(from.getOrigin(), to.getOrigin());
    world.convexSweepTest(&cast, from, to, cb, 0.0);
    if (!cb.hasHit()) return std::nullopt;
    CollisionWorld::Contact c;
    c.object = names.at(static_cast<std::size_t>(cb.m_hitCollisionObject->getUserIndex()));
    c.fraction = cb.m_closestHitFraction;
    c.point_W_m = Eig(cb.m_hitPointWorld);
    return c;
  }

  // Penetration of `cast` placed at p with any object.
  std::optional<CollisionWorld::Contact> Overlap(const btSphereShape& cast, const Eigen::Vector3d& p) const {
    btCollisionObject probe;
    probe.setCollisionShape(const_cast<btSphereShape*>(&cast));
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(Bt(p));
    probe.setWorldTransform(pose);
    struct Callback : btCollisionWorld::ContactResultCallback {
      const btCollisionObject* hit = nullptr;
      btVector3 point;
      btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                               const btCollisionObjectWrapper* b, int, int) override {
        if (cp.getDistance() <= 0 && !hit) {
          hit = a->getCollisionObject()->getUserIndex() >= 0 ? a->getCollisionObject() : b->getCollisionObject();
          point = cp.getPositionWorldOnB();
        }
        return 0;
      }
    } cb;
    probe.setUserIndex(-1);
    const_cast<btCollisionWorld&>(world).contactTest(&probe, cb);
    if (!cb.hit) return std::nullopt;
    CollisionWorld::Contact c;
    c.object = names.at(static_cast<std::size_t>(cb.hit->getUserIndex()));
    c.fraction = 0.0;
    c.point_W_m = Eig(cb.point);
    return c;
  }
};

btTransform At(const Eigen::Vector3d& p) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(Bt(p));
  return t;
}

}  // namespace

// Distance from point c to the segment a-b.
static double SegmentDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double s = dd > 0 ? std::clamp((c - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + s * d - c).norm();
}

struct CollisionWorld::Impl {
  explicit Impl(double r) : vehicle(r), vehicle_radius(r) {}
  btSphereShape vehicle;
  double vehicle_radius;
  BtWorld obstacles;
  // Each obstacle's bounding sphere (centre, radius): a sweep that passes farther from every
  // one than its radius + the vehicle's cannot touch anything, and skips Bullet.
  std::vector<std::pair<Eigen::Vector3d, double>> bounds;
  std::unique_ptr<BtWorld> target;  // the target sphere at the origin; swept in relative coordinates

  // Free space around the last point checked: no obstacle within `clear_radius` of `clear_at`
  // (so a segment inside that ball touches nothing; the triangle inequality, no square roots
  // per obstacle until the vehicle leaves it).
  mutable Eigen::Vector3d clear_at = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable double clear_radius = -1.0;

  bool MayTouch(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    constexpr double kSlack = 0.01;  // m: Bullet's 1 mm margins and round-off
    if (bounds.empty()) return false;
    const double r2 = clear_radius * clear_radius;
    if (clear_radius > 0 && (a - clear_at).squaredNorm() < r2 && (b - clear_at).squaredNorm() < r2) return false;
    double clearance = std::numeric_limits<double>::infinity();
    for (const auto& [c, r] : bounds) {
      const double gap = SegmentDistance(a, b, c) - (r + vehicle_radius + kSlack);
      if (gap <= 0) return true;
      clearance = std::min(clearance, gap);
    }
    // The segment is clear by `clearance`: so is the ball of that radius around its start.
    clear_at = a;
    clear_radius = clearance;
    return false;
  }
};

CollisionWorld::CollisionWorld(double vehicle_radius_m) : impl_(std::make_unique<Impl>(vehicle_radius_m)) {}
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::AddSphere(const std::string& name, const Eigen::Vector3d& centre_W_m, double radius_m) {
  impl_->obstacles.Add(name, std::make_unique<btSphereShape>(radius_m), At(centre_W_m));
  impl_->bounds.emplace_back(centre_W_m, radius_m);
  impl_->clear_radius = -1.0;  // a new obstacle: the free ball is unknown
}

void CollisionWorld::AddCylinder(const std::string& name, const Eigen::Vector3d& base_W_m, double radius_m,
                                 double height_m) {
  // btCylinderShapeZ: axis along the local z (NED down), centred on its middle.
  impl_->obstacles.Add(name, std::make_unique<btCylinderShapeZ>(btVector3(radius_m, radius_m, height_m / 2)),
                       At(base_W_m - Eigen::Vector3d(0, 0, height_m / 2)));
  impl_->bounds.emplace_back(base_W_m - Eigen::Vector3d(0, 0, height_m / 2), std::hypot(radius_m, height_m / 2));
  impl_->clear_radius = -1.0;
}

void CollisionWorld::AddCone(const std::string& name, const Eigen::Vector3d& base_W_m, double radius_m,
                             double height_m) {
  // btConeShapeZ has its apex at +z (NED down) and its centre half-way up; flip it about x.
  btTransform pose = At(base_W_m - Eigen::Vector3d(0, 0, height_m / 2));
  pose.setRotation(btQuaternion(btVector3(1, 0, 0), SIMD_PI));
  impl_->obstacles.Add(name, std::make_unique<btConeShapeZ>(radius_m, height_m), pose);
  impl_->bounds.emplace_back(base_W_m - Eigen::Vector3d(0, 0, height_m / 2), std::hypot(radius_m, height_m / 2));
  impl_->clear_radius = -1.0;
}

void CollisionWorld::AddBox(const std::string& name, const Eigen::Vector3d& centre_W_m,
                            const Eigen::Vector3d& size_m) {
  const Eigen::Vector3d half = 0.5 * size_m;
  impl_->obstacles.Add(name, std::make_unique<btBoxShape>(btVector3(half.x(), half.y(), half.z())),
                       At(centre_W_m));
  impl_->bounds.emplace_back(centre_W_m, half.norm());
  impl_->clear_radius = -1.0;
}

void CollisionWorld::AddCapsule(const std::string& name, const Eigen::Vector3d& a_W_m, const Eigen::Vector3d& b_W_m,
                                double radius_m) {
  // btCapsuleShapeZ: the segment along the local z, centred; turn local z onto a -> b.
  const Eigen::Vector3d axis = b_W_m - a_W_m, centre = 0.5 * (a_W_m + b_W_m);
  const double len = axis.norm();
  btTransform pose = At(centre);
  if (len > 0.0) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / len);
    pose.setRotation(btQuaternion(q.x(), q.y(), q.z(), q.w()));
  }
  impl_->obstacles.Add(name, std::make_unique<btCapsuleShapeZ>(radius_m, len), pose);
  impl_->bounds.emplace_back(centre, 0.5 * len + radius_m);
  impl_->clear_radius = -1.0;
}

void CollisionWorld::SetTarget(double radius_m) {
  impl_->target = std::make_unique<BtWorld>();
  impl_->target->Add("target", std::make_unique<btSphereShape>(radius_m), At(Eigen::Vector3d::Zero()));
}

int CollisionWorld::obstacle_count() const { return static_cast<int>(impl_->obstacles.objects.size()); }

std::optional<CollisionWorld::Contact> CollisionWorld::SweepObstacles(const Eigen::Vector3d& p0_W_m,
                                                                      const Eigen::Vector3d& p1_W_m) const {
  if (!impl_->MayTouch(p0_W_m, p1_W_m)) return std::nullopt;
  return impl_->obstacles.Sweep(impl_->vehicle, p0_W_m, p1_W_m);
}

std::optional<CollisionWorld::Contact> CollisionWorld::OverlapObstacles(const Eigen::Vector3d& p_W_m) const {
  if (!impl_->MayTouch(p_W_m, p_W_m)) return std::nullopt;
  return impl_->obstacles.Overlap(impl_->vehicle, p_W_m);
}

std::optional<CollisionWorld::Contact> CollisionWorld::SweepTarget(const Eigen::Vector3d& p0_W_m,
                                                                   const Eigen::Vector3d& p1_W_m,
                                                                   const Eigen::Vector3d& c0_W_m,
                                                                   const Eigen::Vector3d& c1_W_m) const {
  if (!impl_->target) return std::nullopt;
  auto c = impl_->target->Sweep(impl_->vehicle, p0_W_m - c0_W_m, p1_W_m - c1_W_m);
  if (!c) c = impl_->target->Overlap(impl_->vehicle, p0_W_m - c0_W_m);
  if (c) c->point_W_m += c0_W_m + c->fraction * (c1_W_m - c0_W_m);
  return c;
}

}  // namespace isim::sim
