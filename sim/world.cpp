// The Bullet picking world: building the multibody arm and the scene from plain
// descriptions, the joint servo, and the classification of the arm's contacts.
#include "sim/world.h"

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "sim/geometry.h"
#include "sim/mesh_file.h"

namespace fragaria::sim {
namespace {

// Bullet's default 4 cm collision margin would swallow fingers, stalks and leaves.
constexpr btScalar kMargin = 0.001f;
// A manifold point counts as touching below this separation.
constexpr btScalar kTouchDistance = 0.001f;
// The fingers' servo gain (1/s): their speed is limited by the grasp's closing speed.
constexpr double kFingerGainPerS = 60.0;

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d eig(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}
btQuaternion bt(const Eigen::Quaterniond& q) {
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
btTransform bt(const Eigen::Isometry3d& t) {
  return btTransform(bt(Eigen::Quaterniond(t.linear()).normalized()), bt(t.translation()));
}
Eigen::Isometry3d eig(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = eig(t.getOrigin());
  return out;
}
Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = p;
  return t;
}

bool contains(const std::string& s, const char* part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

struct World::Impl {
  SceneSpec spec;
  std::shared_ptr<const RobotModel> robot;
  std::filesystem::path scene_dir;

  // Bullet, in construction order (destroyed in reverse by ~Impl).
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleIndexVertexArray>> triangle_arrays;
  std::vector<std::shared_ptr<TriangleMesh>> collision_meshes;  // kept alive for the arrays
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  std::unique_ptr<btMultiBody> arm;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> link_colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;  // per configuration entry

  // Objects: user index of every collision object -> what it is.
  std::vector<WorldObject> objects;

  // Per fruit.
  struct Fruit {
    btCollisionObject* body = nullptr;   // the fruit (static object or rigid body)
    btCollisionObject* stalk = nullptr;  // separate static stalk (Fixed) or nullptr (in body)
    btRigidBody* rigid = nullptr;        // Pendulum: the moving body
    btTypedConstraint* hinge = nullptr;
    bool present = true;
    int fruit_object = -1, stalk_object = -1;
    // Fruit frame z of the body's top (where the stalk leaves it): half the length, or a
    // fruit mesh's highest point as loaded.
    double top_z_m = 0.0;
  };
  std::vector<Fruit> fruits;
  int target = -1;

  // Robot bookkeeping.
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  std::vector<int> arm_dofs, finger_dofs;  // configuration entries
  std::vector<double> q, arm_q, arm_lo, arm_hi, arm_target;
  double finger_target = 0.04, finger_speed = 0.1, finger_force = 20.0;
  std::vector<Eigen::Isometry3d> link_poses;  // world frame, from q
  int left_finger = -1, right_finger = -1;
  double time = 0.0;

  std::vector<Contact> contacts;

  // Visuals.
  struct Visual {
    std::shared_ptr<const TriangleMesh> mesh;
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();  // in the owner's frame
    Material material = Material::Other;
    int object = -1;
    int arm_link = -1;  // >= 0: posed by this link
    int fruit = -1;     // >= 0: posed by this fruit's body frame, hidden when picked
  };
  std::vector<Visual> visuals;

  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  ~Impl() {
    if (world) {
      for (auto& c : constraints) world->removeConstraint(c.get());
      for (auto& m : motors)
        if (m) world->removeMultiBodyConstraint(m.get());
      for (auto& b : bodies) world->removeRigidBody(b.get());
      for (auto& s : statics) world->removeCollisionObject(s.get());
      for (auto& c : link_colliders) world->removeCollisionObject(c.get());
      if (arm) world->removeMultiBody(arm.get());
    }
    constraints.clear();
    motors.clear();
    bodies.clear();
    statics.clear();
    link_colliders.clear();
    arm.reset();
    world.reset();
  }

  int add_object(WorldObject::Kind kind, int index) {
    objects.push_back({kind, index});
    return static_cast<int>(objects.size()) - 1;
  }

  btCollisionShape* keep(btCollisionShape* shape) {
    shapes.emplace_back(shape);
    return shape;
  }

  btCollisionShape* convex_hull(const TriangleMesh& mesh) {
    auto* hull = new btConvexHullShape();
    for (const auto& v : mesh.vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
    hull->setMargin(kMargin);
    hull->recalcLocalAabb();
    return keep(hull);
  }

  btCollisionShape* triangle_mesh(std::shared_ptr<TriangleMesh> mesh) {
    collision_meshes.push_back(mesh);
    auto array = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(mesh->indices.size() / 3), reinterpret_cast<int*>(mesh->indices.data()),
        3 * static_cast<int>(sizeof(std::uint32_t)), static_cast<int>(mesh->vertices.size()),
        const_cast<btScalar*>(mesh->vertices[0].data()), static_cast<int>(sizeof(Eigen::Vector3f)));
    auto* shape = new btBvhTriangleMeshShape(array.get(), true);
    shape->setMargin(kMargin);
    triangle_arrays.push_back(std::move(array));
    return keep(shape);
  }

  btCollisionShape* primitive(const CollisionShape& s) {
    switch (s.type) {
      case ShapeType::Box: {
        auto* box = new btBoxShape(bt(Eigen::Vector3d(s.box_size_m / 2)));
        box->setMargin(kMargin);
        return keep(box);
      }
      case ShapeType::Cylinder: {
        auto* cyl = new btCylinderShapeZ(
            btVector3(btScalar(s.radius_m), btScalar(s.radius_m), btScalar(s.length_m / 2)));
        cyl->setMargin(kMargin);
        return keep(cyl);
      }
      case ShapeType::Sphere:
        return keep(new btSphereShape(btScalar(s.radius_m)));
      case ShapeType::Capsule:
        return keep(new btCapsuleShapeZ(btScalar(s.radius_m), btScalar(s.length_m)));
      case ShapeType::Mesh:
        return convex_hull(load_mesh(s.mesh_path, s.mesh_scale));
    }
    return nullptr;
  }

  std::shared_ptr<const TriangleMesh> visual_mesh(const CollisionShape& s) {
    switch (s.type) {
      case ShapeType::Box:
        return std::make_shared<TriangleMesh>(make_box(s.box_size_m));
      case ShapeType::Cylinder:
        return std::make_shared<TriangleMesh>(make_cylinder(s.radius_m, s.length_m));
      case ShapeType::Sphere:
        return std::make_shared<TriangleMesh>(make_sphere(s.radius_m));
      case ShapeType::Capsule:
        return std::make_shared<TriangleMesh>(make_capsule(s.radius_m, s.length_m));
      case ShapeType::Mesh:
        return std::make_shared<TriangleMesh>(load_mesh(s.mesh_path, s.mesh_scale));
    }
    return nullptr;
  }

  void add_static(btCollisionShape* shape, const Eigen::Isometry3d& at, int object) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape);
    obj->setWorldTransform(bt(at));
    obj->setUserIndex(object);
    world->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    statics.push_back(std::move(obj));
  }

  void build_robot() {
    const RobotModel& m = *robot;
    const int n_links = static_cast<int>(m.links.size()) - 1;
    base = pose(spec.robot.base_position_m, spec.robot.base_orientation);

    auto inertia_diag = [](const RobotLink& l) {
      // Bullet wants principal moments in the link's COM frame; we keep the URDF link's
      // axes and drop the (small) products of inertia of the capsule compounds.
      Eigen::Vector3d d = l.inertia_kgm2.diagonal();
      for (int i = 0; i < 3; ++i) d[i] = std::max(d[i], 1e-7);
      return bt(d);
    };
    auto mass_of = [](const RobotLink& l) { return btScalar(std::max(l.mass_kg, 1e-3)); };

    const RobotLink& root = m.links[0];
    arm = std::make_unique<btMultiBody>(n_links, mass_of(root), inertia_diag(root), true, false);
    arm->setBaseWorldTransform(bt(base * Eigen::Translation3d(root.com_m)));
    arm->setHasSelfCollision(spec.robot.self_collision);
    arm->setLinearDamping(0.0f);
    arm->setAngularDamping(0.0f);

    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const RobotJoint& joint = m.joints[j];
      const RobotLink& child = m.links[joint.child_link];
      const RobotLink& parent = m.links[joint.parent_link];
      const int bullet_link = joint.child_link - 1;
      const int bullet_parent = joint.parent_link - 1;
      const btQuaternion parent_to_this =
          bt(Eigen::Quaterniond(joint.origin.linear().transpose()).normalized());
      const btVector3 parent_com_to_pivot =
          bt(Eigen::Vector3d(joint.origin.translation() - parent.com_m));
      const btVector3 pivot_to_com = bt(child.com_m);
      switch (joint.type) {
        case JointType::Revolute:
          arm->setupRevolute(bullet_link, mass_of(child), inertia_diag(child), bullet_parent,
                             parent_to_this, bt(joint.axis), parent_com_to_pivot, pivot_to_com,
                             true);
          break;
        case JointType::Prismatic:
          arm->setupPrismatic(bullet_link, mass_of(child), inertia_diag(child), bullet_parent,
                              parent_to_this, bt(joint.axis), parent_com_to_pivot, pivot_to_com,
                              true);
          break;
        case JointType::Fixed:
          arm->setupFixed(bullet_link, mass_of(child), inertia_diag(child), bullet_parent,
                          parent_to_this, parent_com_to_pivot, pivot_to_com, true);
          break;
      }
      // Links that touch their parent's parent at the joint (the hand's fingers, the
      // wrist) would report self-collisions that are the same rigid assembly.
      arm->getLink(bullet_link).m_flags |= BT_MULTIBODYLINKFLAGS_DISABLE_PARENT_COLLISION;
      arm->getLink(bullet_link).m_jointDamping = btScalar(joint.damping);
    }
    arm->finalizeMultiDof();
    world->addMultiBody(arm.get());

    // Colliders: link frame = COM frame in Bullet, so shapes are offset by -com.
    for (int l = 0; l <= n_links; ++l) {
      const RobotLink& link = m.links[l];
      const int object = add_object(WorldObject::Kind::ArmLink, l);
      Material material = Material::ArmLink;
      if (contains(link.name, "finger"))
        material = Material::Finger;
      else if (contains(link.name, "hand"))
        material = Material::Hand;
      for (const auto& s : link.collisions) {
        Visual v;
        v.mesh = visual_mesh(s);
        v.local = s.origin;
        v.material = material;
        v.object = object;
        v.arm_link = l;
        visuals.push_back(v);
      }
      if (link.collisions.empty()) continue;
      btCollisionShape* link_shape = nullptr;
      const Eigen::Isometry3d first(Eigen::Translation3d(-link.com_m) * link.collisions[0].origin);
      const bool at_com =
          first.translation().norm() < 1e-12 &&
          (first.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12;
      if (link.collisions.size() == 1 && at_com) {
        link_shape = primitive(link.collisions[0]);  // no compound needed
      } else {
        auto* compound = new btCompoundShape(true, static_cast<int>(link.collisions.size()));
        keep(compound);
        for (const auto& s : link.collisions)
          compound->addChildShape(
              bt(Eigen::Isometry3d(Eigen::Translation3d(-link.com_m) * s.origin)), primitive(s));
        link_shape = compound;
      }
      auto collider = std::make_unique<btMultiBodyLinkCollider>(arm.get(), l - 1);
      collider->setCollisionShape(link_shape);
      collider->forceActivationState(DISABLE_DEACTIVATION);
      collider->setUserIndex(object);
      collider->setFriction(1.0f);
      const int group =
          l == 0 ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter);
      const int mask = l == 0 ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter)
                              : int(btBroadphaseProxy::AllFilter);
      world->addCollisionObject(collider.get(), group, mask);
      if (l == 0)
        arm->setBaseCollider(collider.get());
      else
        arm->getLink(l - 1).m_collider = collider.get();
      link_colliders.push_back(std::move(collider));
    }

    // Configuration entries: fingers are prismatic joints into links named *finger*.
    q.assign(m.dof_count(), 0.0);
    motors.resize(m.dof_count());
    for (int d = 0; d < m.dof_count(); ++d) {
      const RobotJoint& joint = m.joints[m.dof_joints[d]];
      const bool finger =
          joint.type == JointType::Prismatic && contains(m.links[joint.child_link].name, "finger");
      (finger ? finger_dofs : arm_dofs).push_back(d);
      double effort = joint.effort_limit > 0 ? joint.effort_limit : 100.0;
      if (!finger && spec.robot.servo_torque_nm > 0) effort = spec.robot.servo_torque_nm;
      motors[d] = std::make_unique<btMultiBodyJointMotor>(
          arm.get(), joint.child_link - 1, btScalar(0), btScalar(effort * spec.physics.timestep_s));
      world->addMultiBodyConstraint(motors[d].get());
    }
    for (int l = 0; l < static_cast<int>(m.links.size()); ++l) {
      if (contains(m.links[l].name, "leftfinger")) left_finger = l;
      if (contains(m.links[l].name, "rightfinger")) right_finger = l;
    }
    for (int d : arm_dofs) {
      const RobotJoint& joint = m.joints[m.dof_joints[d]];
      arm_lo.push_back(joint.lower);
      arm_hi.push_back(joint.upper);
    }
    arm_q.assign(arm_dofs.size(), 0.0);
    arm_target.assign(arm_dofs.size(), 0.0);

    std::vector<double> home(arm_dofs.size(), 0.0);
    for (std::size_t i = 0; i < home.size() && i < spec.robot.home_joints.size(); ++i)
      home[i] = spec.robot.home_joints[i];
    teleport(home, spec.robot.home_finger_opening_m);
  }

  void read_state() {
    for (int d = 0; d < robot->dof_count(); ++d)
      q[d] = arm->getJointPos(robot->joints[robot->dof_joints[d]].child_link - 1);
    for (std::size_t i = 0; i < arm_dofs.size(); ++i) arm_q[i] = q[arm_dofs[i]];
    forward_kinematics(*robot, q, link_poses);
    for (auto& p : link_poses) p = base * p;
  }

  void teleport(std::span<const double> arm_values, double opening) {
    for (std::size_t i = 0; i < arm_dofs.size(); ++i) {
      const double v =
          std::clamp(i < arm_values.size() ? arm_values[i] : 0.0, arm_lo[i], arm_hi[i]);
      const int link = robot->joints[robot->dof_joints[arm_dofs[i]]].child_link - 1;
      arm->setJointPos(link, btScalar(v));
      arm->setJointVel(link, 0);
      arm_target[i] = v;
    }
    for (int d : finger_dofs) {
      const RobotJoint& joint = robot->joints[robot->dof_joints[d]];
      const double v = std::clamp(opening, joint.lower, joint.upper);
      arm->setJointPos(joint.child_link - 1, btScalar(v));
      arm->setJointVel(joint.child_link - 1, 0);
    }
    finger_target = opening;
    arm->clearForcesAndTorques();
    arm->clearVelocities();
    arm->forwardKinematics(scratch_q, scratch_m);
    arm->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    read_state();
  }

  // Servo: the joint velocity asked for is the gain times the position error, clamped to
  // the joint's velocity limit. The default 60/s halves an error every ~1.4 substeps at
  // 120 Hz, well inside the stability of the implicit velocity motor (gain dt < 2).
  void teleport_fingers(double opening) {
    for (int d : finger_dofs) {
      const RobotJoint& joint = robot->joints[robot->dof_joints[d]];
      const int link = joint.child_link - 1;
      arm->setJointPos(link, btScalar(std::clamp(opening, joint.lower, joint.upper)));
      arm->setJointVel(link, 0);
    }
    finger_target = opening;
    arm->forwardKinematics(scratch_q, scratch_m);
    arm->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    read_state();
  }

  void drive_servos() {
    const double dt = spec.physics.timestep_s;
    const double gain = spec.robot.servo_gain_per_s;
    for (std::size_t i = 0; i < arm_dofs.size(); ++i) {
      const RobotJoint& joint = robot->joints[robot->dof_joints[arm_dofs[i]]];
      const double vmax = !spec.robot.servo_velocity_limited ? 1e9
                          : joint.velocity_limit > 0         ? joint.velocity_limit
                                                             : 2.0;
      const double v = std::clamp(gain * (arm_target[i] - q[arm_dofs[i]]), -vmax, vmax);
      motors[arm_dofs[i]]->setVelocityTarget(btScalar(v), 1.0f);
    }
    for (int d : finger_dofs) {
      const RobotJoint& joint = robot->joints[robot->dof_joints[d]];
      const double target = std::clamp(finger_target, joint.lower, joint.upper);
      const double v = std::clamp(kFingerGainPerS * (target - q[d]), -finger_speed, finger_speed);
      motors[d]->setVelocityTarget(btScalar(v), 1.0f);
      motors[d]->setMaxAppliedImpulse(btScalar(finger_force * dt));
    }
  }

  void build_scene() {
    const double dt = spec.physics.timestep_s;
    (void)dt;
    // Floor.
    if (spec.floor.enabled && spec.floor.mesh) {
      // A ground mesh: its triangles, its origin at the floor's height.
      const int object = add_object(WorldObject::Kind::Floor, -1);
      auto mesh = std::make_shared<TriangleMesh>(load_mesh(*spec.floor.mesh, scene_dir));
      const Eigen::Isometry3d at(Eigen::Translation3d(0.0, 0.0, spec.floor.height_m));
      add_static(triangle_mesh(mesh), at, object);
      visuals.push_back({mesh, at, Material::Floor, object, -1, -1});
    } else if (spec.floor.enabled) {
      const int object = add_object(WorldObject::Kind::Floor, -1);
      add_static(keep(new btStaticPlaneShape(btVector3(0, 0, 1), btScalar(spec.floor.height_m))),
                 Eigen::Isometry3d::Identity(), object);
      Visual v;
      v.mesh = std::make_shared<TriangleMesh>(make_box(Eigen::Vector3d(3.0, 3.0, 0.01)));
      v.local = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, spec.floor.height_m - 0.005));
      v.material = Material::Floor;
      v.object = object;
      visuals.push_back(v);
    }
    // The pedestal the arm's base stands on (drawn only: the arm never reaches
    // below its base, and the floor already bounds the workspace).
    const double pedestal_m = spec.robot.base_position_m.z() - spec.floor.height_m;
    if (pedestal_m > 0.01 && spec.boxes.empty()) {
      Visual v;
      v.mesh = std::make_shared<TriangleMesh>(make_cylinder(0.11, pedestal_m, 24));
      v.local = Eigen::Isometry3d(Eigen::Translation3d(spec.robot.base_position_m.x(),
                                                       spec.robot.base_position_m.y(),
                                                       spec.floor.height_m + 0.5 * pedestal_m));
      v.material = Material::Other;
      for (std::size_t i = 0; i < objects.size(); ++i) {  // it belongs to the arm's base
        if (objects[i].kind == WorldObject::Kind::ArmLink && objects[i].index == 0) {
          v.object = static_cast<int>(i);
        }
      }
      visuals.push_back(v);
    }
    // Boxes: static, they stop the arm; their contacts are not classified (they cost nothing).
    for (std::size_t i = 0; i < spec.boxes.size(); ++i) {
      const BoxSpec& b = spec.boxes[i];
      const int object = add_object(WorldObject::Kind::Box, static_cast<int>(i));
      auto* box = new btBoxShape(bt(Eigen::Vector3d(0.5 * b.size_m)));
      box->setMargin(kMargin);
      const Eigen::Isometry3d at = pose(b.position_m, b.orientation);
      add_static(keep(box), at, object);
      visuals.push_back({std::make_shared<TriangleMesh>(make_box(b.size_m)), at, Material::Other,
                         object, -1, -1});
    }
    // Ridge: static, so a mesh file collides as its triangles.
    if (spec.ridge.enabled) {
      const auto& r = spec.ridge;
      const int object = add_object(WorldObject::Kind::Ridge, -1);
      std::shared_ptr<TriangleMesh> mesh;
      btCollisionShape* shape = nullptr;
      if (r.mesh) {
        mesh = std::make_shared<TriangleMesh>(load_mesh(*r.mesh, scene_dir));
        shape = triangle_mesh(mesh);
      } else {
        mesh = std::make_shared<TriangleMesh>(
            make_ridge(r.bottom_width_m, r.top_width_m, r.height_m, r.length_m));
        shape = convex_hull(*mesh);
      }
      const Eigen::Isometry3d at = pose(r.center_m, r.orientation);
      add_static(shape, at, object);
      visuals.push_back({mesh, at, Material::Soil, object, -1, -1});
    }
    // Leaves: static blades.
    for (std::size_t i = 0; i < spec.leaves.size(); ++i) {
      const auto& leaf = spec.leaves[i];
      const int object = add_object(WorldObject::Kind::Leaf, static_cast<int>(i));
      std::shared_ptr<TriangleMesh> mesh;
      btCollisionShape* shape = nullptr;
      if (leaf.mesh) {
        mesh = std::make_shared<TriangleMesh>(load_mesh(*leaf.mesh, scene_dir));
        shape = triangle_mesh(mesh);
      } else {
        mesh = std::make_shared<TriangleMesh>(
            make_leaf(leaf.length_m, leaf.width_m, leaf.thickness_m));
        // A thin box over the blade's middle (the ovate outline covers about 3/4 of its
        // bounding rectangle); boxes collide robustly with the pads.
        auto* box =
            new btBoxShape(btVector3(btScalar(0.5 * leaf.length_m), btScalar(0.375 * leaf.width_m),
                                     btScalar(0.5 * leaf.thickness_m)));
        box->setMargin(std::min<btScalar>(kMargin, btScalar(0.25 * leaf.thickness_m)));
        shape = keep(box);
      }
      const Eigen::Isometry3d at = pose(leaf.position_m, leaf.orientation);
      add_static(shape, at, object);
      // Leaves bend out of the way: touching one is reported (and priced) but does not
      // stop the arm, as a rigid plate would (unless the scene says it is one).
      if (!leaf.rigid)
        statics.back()->setCollisionFlags(statics.back()->getCollisionFlags() |
                                          btCollisionObject::CF_NO_CONTACT_RESPONSE);
      visuals.push_back({mesh, at, Material::Leaf, object, -1, -1});
    }
    // Fruit with stalks.
    fruits.resize(spec.fruits.size());
    for (std::size_t i = 0; i < spec.fruits.size(); ++i) build_fruit(static_cast<int>(i));
    // Stalks bend away from the palm (the hand's body) instead of stopping it; the
    // fingers still collide with them and can hold one.
    for (auto& collider : link_colliders) {
      const int link = collider->m_link + 1;
      if (!contains(robot->links[link].name, "hand")) continue;
      for (const Fruit& fruit : fruits)
        if (fruit.stalk) fruit.stalk->setIgnoreCollisionCheck(collider.get(), true);
    }
  }

  void build_fruit(int i) {
    const FruitSpec& f = spec.fruits[i];
    Fruit& fruit = fruits[i];
    fruit.fruit_object = add_object(WorldObject::Kind::Fruit, i);
    fruit.stalk_object = add_object(WorldObject::Kind::Stalk, i);
    const Material material = f.ripe ? Material::RipeFruit : Material::UnripeFruit;
    std::shared_ptr<const TriangleMesh> mesh;
    TriangleMesh hull_source;
    fruit.top_z_m = 0.5 * f.length_m;
    if (f.mesh) {
      auto loaded = std::make_shared<TriangleMesh>(load_mesh(*f.mesh, scene_dir));
      hull_source = *loaded;
      fruit.top_z_m = mesh_bounds(*loaded).max().z();
      mesh = loaded;
    } else {
      mesh = std::make_shared<TriangleMesh>(make_strawberry(f.diameter_m, f.length_m));
      hull_source = make_strawberry(f.diameter_m, f.length_m, 12, 8);
    }
    // Collision: a mesh file's hull, or for the procedural berry the hull of two spheres
    // (the shoulders touching the top, a small one at the tip). Bullet's GJK misses
    // contacts between boxes (the finger pads) and flat-faceted hulls of this size in
    // some orientations; sphere hulls are smooth and always found.
    btCollisionShape* fruit_shape = nullptr;
    if (f.mesh) {
      fruit_shape = convex_hull(hull_source);
    } else {
      const double shoulder_r = 0.5 * f.diameter_m;
      const double tip_r = 0.15 * shoulder_r;
      const double shoulder_z = 0.5 * f.length_m - shoulder_r;
      const double tip_z = -0.5 * f.length_m + tip_r;
      btVector3 centres[2] = {btVector3(0, 0, btScalar(shoulder_z)),
                              btVector3(0, 0, btScalar(tip_z))};
      btScalar radii[2] = {btScalar(shoulder_r), btScalar(tip_r)};
      const int count = shoulder_z > tip_z ? 2 : 1;
      if (count == 1) centres[0] = btVector3(0, 0, 0);
      fruit_shape = keep(new btMultiSphereShape(centres, radii, count));
      fruit_shape->setMargin(kMargin);  // the default 4 cm would exceed the radii
    }
    const Eigen::Isometry3d at = pose(f.position_m, f.orientation);
    visuals.push_back({mesh, Eigen::Isometry3d::Identity(), material, fruit.fruit_object, -1, i});
    if (f.stalk_mesh && f.stalk_attachment == StalkAttachment::Fixed) {
      // A stalk or branch mesh in the fruit frame: static, so it collides as its triangles.
      auto stalk = std::make_shared<TriangleMesh>(load_mesh(*f.stalk_mesh, scene_dir));
      add_static(fruit_shape, at, fruit.fruit_object);
      fruit.body = statics.back().get();
      add_static(triangle_mesh(stalk), at, fruit.stalk_object);
      fruit.stalk = statics.back().get();
      visuals.push_back(
          {stalk, Eigen::Isometry3d::Identity(), Material::Stalk, fruit.stalk_object, -1, i});
      return;
    }
    if (!f.stalk_path_m.empty()) {
      // A bent stalk or branch: one capsule per segment of the path, in the fruit frame.
      auto* compound = new btCompoundShape(true, static_cast<int>(f.stalk_path_m.size()));
      keep(compound);
      for (std::size_t k = 0; k + 1 < f.stalk_path_m.size(); ++k) {
        const Eigen::Vector3d a = f.stalk_path_m[k], b = f.stalk_path_m[k + 1];
        const double length = (b - a).norm();
        if (length <= 0.0) continue;
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.linear() =
            Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a) / length)
                .toRotationMatrix();
        local.translation() = 0.5 * (a + b);
        auto* capsule = new btCapsuleShapeZ(btScalar(f.stalk_radius_m), btScalar(length));
        compound->addChildShape(bt(local), keep(capsule));
        visuals.push_back(
            {std::make_shared<TriangleMesh>(make_capsule(f.stalk_radius_m, length, 8, 4)), local,
             Material::Stalk, fruit.stalk_object, -1, i});
      }
      add_static(fruit_shape, at, fruit.fruit_object);
      fruit.body = statics.back().get();
      add_static(compound, at, fruit.stalk_object);
      fruit.stalk = statics.back().get();
      return;
    }
    // The stalk as a capsule of its length (smooth, like the fruit), or a swinging stalk
    // mesh's convex hull.
    btCollisionShape* stalk_shape = nullptr;
    Eigen::Isometry3d stalk_local = Eigen::Isometry3d::Identity();
    // The ball joint of a swinging fruit: the stalk's upper end.
    Eigen::Vector3d pivot(0.0, 0.0, fruit.top_z_m + f.stalk_length_m);
    if (f.stalk_mesh) {
      auto stalk = std::make_shared<TriangleMesh>(load_mesh(*f.stalk_mesh, scene_dir));
      stalk_shape = convex_hull(*stalk);
      const Eigen::AlignedBox3f b = mesh_bounds(*stalk);
      pivot = Eigen::Vector3d(b.center().x(), b.center().y(), b.max().z());
      visuals.push_back(
          {stalk, Eigen::Isometry3d::Identity(), Material::Stalk, fruit.stalk_object, -1, i});
    } else {
      stalk_shape = keep(
          new btCapsuleShapeZ(btScalar(f.stalk_radius_m),
                              btScalar(std::max(0.0, f.stalk_length_m - 2 * f.stalk_radius_m))));
      // Stalk centre in the fruit frame: it leaves the top along +z.
      stalk_local =
          Eigen::Isometry3d(Eigen::Translation3d(0, 0, fruit.top_z_m + 0.5 * f.stalk_length_m));
      visuals.push_back(
          {std::make_shared<TriangleMesh>(make_stalk(f.stalk_radius_m, f.stalk_length_m)),
           Eigen::Isometry3d(Eigen::Translation3d(0, 0, fruit.top_z_m)), Material::Stalk,
           fruit.stalk_object, -1, i});
    }

    if (f.stalk_attachment == StalkAttachment::Fixed) {
      add_static(fruit_shape, at, fruit.fruit_object);
      fruit.body = statics.back().get();
      add_static(stalk_shape, at * stalk_local, fruit.stalk_object);
      fruit.stalk = statics.back().get();
      return;
    }
    // Pendulum: fruit and stalk are one body hanging from a ball joint at the stalk's top.
    auto* compound = new btCompoundShape(true, 2);
    keep(compound);
    compound->addChildShape(btTransform::getIdentity(), fruit_shape);
    compound->addChildShape(bt(stalk_local), stalk_shape);
    btVector3 inertia(0, 0, 0);
    const btScalar mass = btScalar(f.mass_kg);
    fruit_shape->calculateLocalInertia(mass, inertia);
    auto state = std::make_unique<btDefaultMotionState>(bt(at));
    btRigidBody::btRigidBodyConstructionInfo info(mass, state.get(), compound, inertia);
    info.m_linearDamping = 0.3f;
    info.m_angularDamping = 0.6f;
    info.m_friction = 1.0f;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(fruit.fruit_object);
    body->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(body.get());
    auto hinge = std::make_unique<btPoint2PointConstraint>(*body, bt(pivot));
    world->addConstraint(hinge.get(), true);
    fruit.body = body.get();
    fruit.rigid = body.get();
    fruit.hinge = hinge.get();
    motion_states.push_back(std::move(state));
    bodies.push_back(std::move(body));
    constraints.push_back(std::move(hinge));
  }

  Eigen::Isometry3d fruit_frame(int i) const {
    const Fruit& fruit = fruits[i];
    if (fruit.rigid) return eig(fruit.rigid->getWorldTransform());
    return pose(spec.fruits[i].position_m, spec.fruits[i].orientation);
  }

  // What an arm contact with collision object `other` is; false if not classified.
  bool classify(const btCollisionObject* other, const btVector3& local_point, int arm_link,
                Contact& c) const {
    const int id = other->getUserIndex();
    if (id < 0 || id >= static_cast<int>(objects.size())) return false;
    const WorldObject& o = objects[id];
    c.object_index = -1;
    switch (o.kind) {
      case WorldObject::Kind::ArmLink:
        c.kind = ContactKind::SelfCollision;
        c.object_index = o.index;
        return o.index != arm_link;
      case WorldObject::Kind::Fruit: {
        const FruitSpec& f = spec.fruits[o.index];
        c.object_index = o.index;
        if (fruits[o.index].rigid && local_point.z() > fruits[o.index].top_z_m) {
          c.kind = ContactKind::Stalk;  // the stalk part of a swinging fruit's body
        } else if (o.index == target) {
          c.kind = ContactKind::TargetFruit;
        } else {
          c.kind = f.ripe ? ContactKind::OtherRipeFruit : ContactKind::UnripeFruit;
        }
        return true;
      }
      case WorldObject::Kind::Stalk:
        c.kind = ContactKind::Stalk;
        c.object_index = o.index;
        return true;
      case WorldObject::Kind::Leaf:
        c.kind = ContactKind::Leaf;
        c.object_index = o.index;
        return true;
      case WorldObject::Kind::Ridge:
        c.kind = ContactKind::Ridge;
        return true;
      case WorldObject::Kind::Floor:
        c.kind = ContactKind::Floor;
        return true;
      case WorldObject::Kind::Box:
        return false;
    }
    return false;
  }

  void collect_contacts() {
    const double dt = spec.physics.timestep_s;
    const int n = dispatcher->getNumManifolds();
    for (int m = 0; m < n; ++m) {
      const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      const int ida = a->getUserIndex(), idb = b->getUserIndex();
      if (ida < 0 || idb < 0) continue;
      const bool a_arm = objects[ida].kind == WorldObject::Kind::ArmLink;
      const bool b_arm = objects[idb].kind == WorldObject::Kind::ArmLink;
      if (!a_arm && !b_arm) continue;
      const bool arm_is_a = a_arm;
      const btCollisionObject* other = arm_is_a ? b : a;
      const int arm_link = objects[arm_is_a ? ida : idb].index;
      double force = 0.0;
      int touching = -1;
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& pt = manifold->getContactPoint(p);
        if (pt.getDistance() > kTouchDistance) continue;
        force += pt.getAppliedImpulse() / dt;
        if (touching < 0) touching = p;
      }
      if (touching < 0) continue;
      const btManifoldPoint& pt = manifold->getContactPoint(touching);
      Contact c;
      c.arm_link = arm_link;
      const btVector3 local = arm_is_a ? pt.m_localPointB : pt.m_localPointA;
      if (!classify(other, local, arm_link, c)) continue;
      // Self-contacts: report each pair once, from the lower link.
      if (c.kind == ContactKind::SelfCollision && c.object_index < arm_link) continue;
      c.position_m = eig(arm_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      c.normal_force_n = force;
      auto same = std::find_if(contacts.begin(), contacts.end(), [&](const Contact& e) {
        return e.kind == c.kind && e.arm_link == c.arm_link && e.object_index == c.object_index;
      });
      if (same == contacts.end())
        contacts.push_back(c);
      else
        same->normal_force_n = std::max(same->normal_force_n, c.normal_force_n);
    }
  }
};

World::World(const SceneSpec& spec, std::shared_ptr<const RobotModel> robot)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.spec = spec;
  w.scene_dir = spec.source_path.empty() ? std::filesystem::current_path()
                                         : std::filesystem::path(spec.source_path).parent_path();
  if (!robot) {
    std::filesystem::path urdf(spec.robot.urdf);
    if (urdf.is_relative()) urdf = w.scene_dir / urdf;
    robot = std::make_shared<RobotModel>(load_urdf(urdf.string()));
  }
  w.robot = std::move(robot);

  w.config = std::make_unique<btDefaultCollisionConfiguration>();
  w.dispatcher = std::make_unique<btCollisionDispatcher>(w.config.get());
  w.broadphase = std::make_unique<btDbvtBroadphase>();
  w.solver = std::make_unique<btMultiBodyConstraintSolver>();
  w.world = std::make_unique<btMultiBodyDynamicsWorld>(w.dispatcher.get(), w.broadphase.get(),
                                                       w.solver.get(), w.config.get());
  w.world->setGravity(bt(spec.physics.gravity_mps2));
  // Deterministic, history-free solving: no random constraint order, no warm start
  // across a rebuilt world (a fresh World always starts from the same state anyway).
  w.world->getSolverInfo().m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // The joint motors are solved iteratively with the whole arm coupled through its mass
  // matrix; Bullet's default 10 iterations leave joint 1 far below its torque-limited
  // acceleration. 25 gets the servo close to its limits (test_world) at ~6,700 env
  // steps/s; 50 (pybullet's default) costs 20% more for little gain.
  w.world->getSolverInfo().m_numIterations = 25;

  w.build_robot();
  w.build_scene();
  w.read_state();
}

World::~World() = default;

const SceneSpec& World::spec() const {
  return impl_->spec;
}
const RobotModel& World::robot() const {
  return *impl_->robot;
}
const std::shared_ptr<const RobotModel>& World::robot_ptr() const {
  return impl_->robot;
}

int World::arm_joint_count() const {
  return static_cast<int>(impl_->arm_dofs.size());
}
std::span<const double> World::arm_joint_positions() const {
  return impl_->arm_q;
}
std::span<const double> World::arm_lower_limits() const {
  return impl_->arm_lo;
}
std::span<const double> World::arm_upper_limits() const {
  return impl_->arm_hi;
}
std::span<const double> World::configuration() const {
  return impl_->q;
}
std::span<const double> World::arm_targets() const {
  return impl_->arm_target;
}

void World::set_arm_targets(std::span<const double> targets_rad) {
  Impl& w = *impl_;
  for (std::size_t i = 0; i < w.arm_target.size() && i < targets_rad.size(); ++i)
    w.arm_target[i] = std::clamp(targets_rad[i], w.arm_lo[i], w.arm_hi[i]);
}

void World::set_finger_command(double opening_m, double speed_mps, double force_n) {
  impl_->finger_target = opening_m;
  impl_->finger_speed = speed_mps;
  impl_->finger_force = force_n;
}

double World::finger_opening_m() const {
  const Impl& w = *impl_;
  if (w.finger_dofs.empty()) return 0.0;
  double sum = 0.0;
  for (int d : w.finger_dofs) sum += w.q[d];
  return sum / static_cast<double>(w.finger_dofs.size());
}

void World::teleport_arm(std::span<const double> q_rad, double finger_opening_m) {
  impl_->teleport(q_rad, finger_opening_m);
}

void World::teleport_fingers(double finger_opening_m) {
  impl_->teleport_fingers(finger_opening_m);
}

void World::step(int substeps) {
  Impl& w = *impl_;
  w.contacts.clear();
  const btScalar dt = btScalar(w.spec.physics.timestep_s);
  for (int s = 0; s < substeps; ++s) {
    w.drive_servos();
    w.world->stepSimulation(dt, 0, dt);
    w.time += w.spec.physics.timestep_s;
    w.read_state();
    w.collect_contacts();
  }
}

const std::vector<Contact>& World::contacts() const {
  return impl_->contacts;
}
double World::time_s() const {
  return impl_->time;
}

int World::fruit_count() const {
  return static_cast<int>(impl_->fruits.size());
}
bool World::fruit_present(int fruit) const {
  return impl_->fruits.at(fruit).present;
}

void World::remove_fruit(int fruit) {
  Impl& w = *impl_;
  auto& f = w.fruits.at(fruit);
  if (!f.present) return;
  f.present = false;
  if (f.hinge) w.world->removeConstraint(f.hinge);
  if (f.rigid)
    w.world->removeRigidBody(f.rigid);
  else if (f.body)
    w.world->removeCollisionObject(f.body);
  if (f.stalk) w.world->removeCollisionObject(f.stalk);
  if (w.target == fruit) w.target = -1;
}

Eigen::Vector3d World::fruit_position(int fruit) const {
  return impl_->fruit_frame(fruit).translation();
}
Eigen::Isometry3d World::fruit_pose(int fruit) const {
  return impl_->fruit_frame(fruit);
}
Eigen::Vector3d World::fruit_target_point(int fruit) const {
  return impl_->fruit_frame(fruit) * impl_->spec.fruits.at(fruit).target_offset_m;
}

void World::set_target_fruit(int fruit) {
  impl_->target = fruit;
}
int World::target_fruit() const {
  return impl_->target;
}

Eigen::Isometry3d World::base_pose() const {
  return impl_->base;
}
Eigen::Isometry3d World::link_pose(int link) const {
  return impl_->link_poses.at(link);
}
const std::vector<Eigen::Isometry3d>& World::link_poses() const {
  return impl_->link_poses;
}

Eigen::Isometry3d World::physics_link_pose(int link) const {
  const Impl& w = *impl_;
  // Bullet's link frames sit at the centre of mass, with the URDF link's axes.
  const btTransform com =
      link == 0 ? w.arm->getBaseWorldTransform() : w.arm->getLink(link - 1).m_cachedWorldTransform;
  return eig(com) * Eigen::Translation3d(-w.robot->links[link].com_m);
}
std::span<const int> World::arm_dof_indices() const {
  return impl_->arm_dofs;
}

int World::end_effector_link() const {
  const Impl& w = *impl_;
  if (w.left_finger >= 0 && w.right_finger >= 0)
    return w.robot->joints[w.robot->links[w.left_finger].parent_joint].parent_link;
  return static_cast<int>(w.link_poses.size()) - 1;
}

Eigen::Vector3d World::end_effector_point_in_link() const {
  const Impl& w = *impl_;
  if (w.left_finger >= 0 && w.right_finger >= 0) {
    // The fingers' prismatic travel is symmetric and cancels in the mean.
    const auto& left = w.robot->joints[w.robot->links[w.left_finger].parent_joint];
    const auto& right = w.robot->joints[w.robot->links[w.right_finger].parent_joint];
    const Eigen::Vector3d p = w.spec.robot.finger_point_m;
    return 0.5 * (left.origin * p + right.origin * Eigen::Vector3d(p.x(), -p.y(), p.z()));
  }
  return Eigen::Vector3d::Zero();
}

int World::left_finger_link() const {
  return impl_->left_finger;
}
int World::right_finger_link() const {
  return impl_->right_finger;
}

Eigen::Vector3d World::end_effector_position() const {
  const Impl& w = *impl_;
  if (w.left_finger >= 0 && w.right_finger >= 0)
    return 0.5 * (left_finger_point() + right_finger_point());
  return w.link_poses.back().translation();
}

Eigen::Vector3d World::left_finger_point() const {
  const Impl& w = *impl_;
  if (w.left_finger < 0) return w.link_poses.back().translation();
  return w.link_poses[w.left_finger] * w.spec.robot.finger_point_m;
}

Eigen::Vector3d World::right_finger_point() const {
  const Impl& w = *impl_;
  if (w.right_finger < 0) return w.link_poses.back().translation();
  const Eigen::Vector3d p = w.spec.robot.finger_point_m;
  return w.link_poses[w.right_finger] * Eigen::Vector3d(p.x(), -p.y(), p.z());
}

bool World::is_hand_link(int link) const {
  const auto& links = impl_->robot->links;
  if (link < 0 || link >= static_cast<int>(links.size())) return false;
  return contains(links[link].name, "hand") || contains(links[link].name, "finger");
}

Eigen::Quaterniond World::finger_orientation() const {
  const Impl& w = *impl_;
  const int link = w.left_finger >= 0 ? w.left_finger : static_cast<int>(w.link_poses.size()) - 1;
  return Eigen::Quaterniond(w.link_poses[link].linear());
}

double World::finger_height_difference_m() const {
  const Impl& w = *impl_;
  if (w.left_finger < 0 || w.right_finger < 0) return 0.0;
  return left_finger_point().z() - right_finger_point().z();
}

const std::vector<WorldObject>& World::objects() const {
  return impl_->objects;
}

std::vector<VisualInstance> World::visuals() const {
  const Impl& w = *impl_;
  std::vector<VisualInstance> out;
  out.reserve(w.visuals.size());
  for (const auto& v : w.visuals) {
    Eigen::Isometry3d at = v.local;
    if (v.arm_link >= 0) at = w.link_poses[v.arm_link] * v.local;
    if (v.fruit >= 0) {
      if (!w.fruits[v.fruit].present) continue;
      at = w.fruit_frame(v.fruit) * v.local;
    }
    VisualInstance inst;
    inst.mesh = v.mesh;
    inst.pose = at.cast<float>();
    inst.material = v.material;
    inst.object_id = v.object;
    out.push_back(inst);
  }
  return out;
}

}  // namespace fragaria::sim
