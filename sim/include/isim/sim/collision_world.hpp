// The collision world (Bullet, double precision): static obstacles and one moving target
// sphere, queried with continuous sweeps of the vehicle's collision sphere along each
// integration interval, so a fast pass between two steps still finds its contact.
//
// Shapes other than spheres carry a 1 mm collision margin.
//
// Ground contact is not in here: the integrator finds it exactly as a root of the state
// (sim/runner.cpp), including the touch-down speed that decides landing vs crash.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace isim::sim {

class CollisionWorld {
 public:
  struct Contact {
    std::string object;        // the name given when the object was added ("target" for it)
    double fraction = 0.0;     // position along the sweep where contact begins, 0..1
    Eigen::Vector3d point_W_m = Eigen::Vector3d::Zero();  // contact point, NED
  };

  explicit CollisionWorld(double vehicle_radius_m);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Static obstacles (NED; "up" is -z). Names appear in contact reports.
  void AddSphere(const std::string& name, const Eigen::Vector3d& centre_W_m, double radius_m);
  // A vertical cylinder standing on `base_W_m` (its foot point).
  void AddCylinder(const std::string& name, const Eigen::Vector3d& base_W_m, double radius_m,
                   double height_m);
  // A vertical cone, apex up, its base circle centred at `base_W_m`.
  void AddCone(const std::string& name, const Eigen::Vector3d& base_W_m, double radius_m,
               double height_m);
  // An axis-aligned box of extents `size_m` (N, E, down) centred at `centre_W_m`.
  void AddBox(const std::string& name, const Eigen::Vector3d& centre_W_m, const Eigen::Vector3d& size_m);
  // A capsule of `radius_m` about the segment a-b (a piece of a wire).
  void AddCapsule(const std::string& name, const Eigen::Vector3d& a_W_m, const Eigen::Vector3d& b_W_m,
                  double radius_m);
  // The moving target (one sphere).
  void SetTarget(double radius_m);

  int obstacle_count() const;

  // First contact of the vehicle sphere moving linearly from p0 to p1 with a static obstacle.
  // A sweep that starts inside an obstacle need not report it: check the first position with
  // OverlapObstacles (later sweeps start where a contact-free one ended).
  std::optional<Contact> SweepObstacles(const Eigen::Vector3d& p0_W_m, const Eigen::Vector3d& p1_W_m) const;
  // An obstacle the vehicle sphere at p penetrates or touches.
  std::optional<Contact> OverlapObstacles(const Eigen::Vector3d& p_W_m) const;
  // First contact with the target while the vehicle moves p0 -> p1 and the target c0 -> c1 over
  // the same interval (both linearly): a sweep of the relative motion.
  std::optional<Contact> SweepTarget(const Eigen::Vector3d& p0_W_m, const Eigen::Vector3d& p1_W_m,
                                     const Eigen::Vector3d& c0_W_m, const Eigen::Vector3d& c1_W_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isim::sim
