// Reading a URDF with urdfdom into a RobotModel, and the model's kinematics.
#include "sim/robot_model.h"

#include "sim/input/input_error.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fragaria::sim {
namespace {

struct UrdfError : InputError {
  using InputError::InputError;
};

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw UrdfError(source + ": " + what);
}

// urdfdom reports its parse errors through console_bridge; collect them so that the
// exception can say what was wrong instead of only "parse failed".
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& parser_mutex() {
  static std::mutex m;  // console_bridge's handler is process-wide
  return m;
}

// URDF has no capsule; pybullet reads <capsule radius length>. urdfdom would reject the
// element, so capsules are handed to it as cylinders and remembered here by
// (link name, index among that link's <collision> elements).
std::set<std::pair<std::string, int>> rewrite_capsules(std::string& xml) {
  std::set<std::pair<std::string, int>> capsules;
  std::string link;
  int collision_index = -1;
  bool in_collision = false;
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    if (xml.compare(pos, 4, "<!--") == 0) {
      const auto end = xml.find("-->", pos);
      if (end == std::string::npos) break;
      pos = end + 3;
      continue;
    }
    auto starts = [&](const char* tag) {
      const std::size_t n = std::char_traits<char>::length(tag);
      if (xml.compare(pos, n, tag) != 0) return false;
      const char next = pos + n < xml.size() ? xml[pos + n] : '>';
      return next == ' ' || next == '>' || next == '/' || next == '\t' || next == '\n' ||
             next == '\r';
    };
    const auto tag_end = xml.find('>', pos);
    if (starts("<link")) {
      link.clear();
      const auto name_at = xml.find("name", pos);
      if (name_at != std::string::npos && name_at < tag_end) {
        const auto q1 = xml.find_first_of("\"'", name_at);
        const auto q2 = xml.find(xml[q1], q1 + 1);
        link = xml.substr(q1 + 1, q2 - q1 - 1);
      }
      collision_index = -1;
    } else if (starts("<collision")) {
      ++collision_index;
      in_collision = tag_end != std::string::npos && xml[tag_end - 1] != '/';
    } else if (starts("</collision")) {
      in_collision = false;
    } else if (starts("<capsule")) {
      if (in_collision) capsules.insert({link, collision_index});
      xml.replace(pos, 8, "<cylinder");
    }
    ++pos;
  }
  return capsules;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (q.norm() > 0) q.normalize();
  t.linear() = q.toRotationMatrix();
  return t;
}

std::string resolve_mesh_path(const std::string& filename, const std::string& source) {
  std::string path = filename;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.rfind("package://", 0) == 0) path = path.substr(10);
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
  return p.lexically_normal().string();
}

}  // namespace

int RobotModel::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::joint_index(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::require_link(const std::string& link_name) const {
  const int i = link_index(link_name);
  if (i < 0) fail(source_path, "no link named '" + link_name + "' (expected in the robot)");
  return i;
}

RobotModel load_urdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path)) fail(path, "URDF file does not exist");
    throw std::runtime_error(path + ": cannot read the URDF file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), path);
}

RobotModel parse_urdf(const std::string& xml_in, const std::string& source) {
  std::string xml = xml_in;
  const auto capsules = rewrite_capsules(xml);

  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string parser_messages;
  {
    std::lock_guard lock(parser_mutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    parser_messages = handler.messages;
  }
  if (!urdf_model)
    fail(source, "not a valid URDF (" +
                     (parser_messages.empty() ? "urdfdom parse failed" : parser_messages) + ")");
  const auto root = urdf_model->getRoot();
  if (!root) fail(source, "URDF has no root link");

  RobotModel model;
  model.name = urdf_model->getName();
  model.source_path = source;

  // Depth-first from the root, children in the URDF's order, so parents come first.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit =
      [&](const urdf::LinkConstSharedPtr& link, int parent_joint) {
        RobotLink out;
        out.name = link->name;
        out.parent_joint = parent_joint;
        const std::string where = "link '" + link->name + "'";
        if (link->inertial) {
          const auto& in = *link->inertial;
          if (!(in.mass >= 0))
            fail(source,
                 where + " <inertial><mass>: " + std::to_string(in.mass) + " (expected >= 0)");
          out.mass_kg = in.mass;
          const Eigen::Isometry3d origin = to_isometry(in.origin);
          out.com_m = origin.translation();
          Eigen::Matrix3d inertia;
          inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          out.inertia_kgm2 = origin.linear() * inertia * origin.linear().transpose();
        }
        int index = 0;
        for (const auto& collision : link->collision_array) {
          const std::string cwhere = where + " <collision> #" + std::to_string(index + 1);
          if (!collision || !collision->geometry) fail(source, cwhere + ": no <geometry>");
          CollisionShape shape;
          shape.origin = to_isometry(collision->origin);
          const auto& g = *collision->geometry;
          auto positive = [&](double v, const char* what) {
            if (!(v > 0))
              fail(source, cwhere + " " + what + ": " + std::to_string(v) + " (expected > 0)");
          };
          switch (g.type) {
            case urdf::Geometry::BOX: {
              const auto& box = static_cast<const urdf::Box&>(g);
              shape.type = ShapeType::Box;
              shape.box_size_m = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
              positive(box.dim.x, "<box size> x");
              positive(box.dim.y, "<box size> y");
              positive(box.dim.z, "<box size> z");
              break;
            }
            case urdf::Geometry::CYLINDER: {
              const auto& cyl = static_cast<const urdf::Cylinder&>(g);
              const bool capsule = capsules.count({link->name, index}) > 0;
              shape.type = capsule ? ShapeType::Capsule : ShapeType::Cylinder;
              shape.radius_m = cyl.radius;
              shape.length_m = cyl.length;
              positive(cyl.radius, capsule ? "<capsule radius>" : "<cylinder radius>");
              if (capsule) {
                if (!(cyl.length >= 0))
                  fail(source, cwhere + " <capsule length>: " + std::to_string(cyl.length) +
                                   " (expected >= 0)");
              } else {
                positive(cyl.length, "<cylinder length>");
              }
              break;
            }
            case urdf::Geometry::SPHERE: {
              const auto& sphere = static_cast<const urdf::Sphere&>(g);
              shape.type = ShapeType::Sphere;
              shape.radius_m = sphere.radius;
              positive(sphere.radius, "<sphere radius>");
              break;
            }
            case urdf::Geometry::MESH: {
              const auto& mesh = static_cast<const urdf::Mesh&>(g);
              shape.type = ShapeType::Mesh;
              shape.mesh_path = resolve_mesh_path(mesh.filename, source);
              shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
              if (!std::filesystem::exists(shape.mesh_path))
                fail(source, cwhere + " <mesh filename>: '" + mesh.filename +
                                 "' (no such file: " + shape.mesh_path + ")");
              break;
            }
          }
          out.collisions.push_back(shape);
          ++index;
        }
        const int link_index = static_cast<int>(model.links.size());
        model.links.push_back(std::move(out));

        for (const auto& child_joint : link->child_joints) {
          RobotJoint joint;
          joint.name = child_joint->name;
          const std::string jwhere = "joint '" + joint.name + "'";
          switch (child_joint->type) {
            case urdf::Joint::REVOLUTE:
              joint.type = JointType::Revolute;
              break;
            case urdf::Joint::CONTINUOUS:
              joint.type = JointType::Revolute;
              break;
            case urdf::Joint::PRISMATIC:
              joint.type = JointType::Prismatic;
              break;
            case urdf::Joint::FIXED:
              joint.type = JointType::Fixed;
              break;
            default:
              fail(source, jwhere +
                               " type: not supported (expected revolute, continuous, "
                               "prismatic or fixed)");
          }
          joint.parent_link = link_index;
          joint.origin = to_isometry(child_joint->parent_to_joint_origin_transform);
          const auto& a = child_joint->axis;
          joint.axis = Eigen::Vector3d(a.x, a.y, a.z);
          if (joint.type != JointType::Fixed) {
            if (!(joint.axis.norm() > 1e-9)) fail(source, jwhere + " <axis>: zero vector");
            joint.axis.normalize();
            if (child_joint->type == urdf::Joint::CONTINUOUS) {
              joint.lower = -std::numeric_limits<double>::infinity();
              joint.upper = std::numeric_limits<double>::infinity();
            } else {
              if (!child_joint->limits) fail(source, jwhere + ": <limit> missing");
              joint.lower = child_joint->limits->lower;
              joint.upper = child_joint->limits->upper;
              if (!(joint.lower <= joint.upper))
                fail(source, jwhere + " <limit>: lower " + std::to_string(joint.lower) +
                                 " > upper " + std::to_string(joint.upper));
            }
            if (child_joint->limits) {
              joint.velocity_limit = child_joint->limits->velocity;
              joint.effort_limit = child_joint->limits->effort;
            }
            if (child_joint->dynamics) {
              joint.damping = child_joint->dynamics->damping;
              joint.friction = child_joint->dynamics->friction;
            }
            joint.dof_index = model.dof_count();
            model.dof_joints.push_back(static_cast<int>(model.joints.size()));
          }
          const auto child = urdf_model->getLink(child_joint->child_link_name);
          if (!child)
            fail(source,
                 jwhere + " <child link>: '" + child_joint->child_link_name + "' is not a link");
          joint.child_link = static_cast<int>(model.links.size());
          const int joint_index = static_cast<int>(model.joints.size());
          model.joints.push_back(joint);
          visit(child, joint_index);
        }
      };
  visit(root, -1);
  return model;
}

void forward_kinematics(const RobotModel& model, std::span<const double> q,
                        std::vector<Eigen::Isometry3d>& link_poses) {
  link_poses.resize(model.links.size());
  link_poses[0] = Eigen::Isometry3d::Identity();
  for (const auto& joint : model.joints) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.dof_index >= 0) {
      const double value = joint.dof_index < static_cast<int>(q.size()) ? q[joint.dof_index] : 0.0;
      if (joint.type == JointType::Revolute)
        motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
      else
        motion.translation() = value * joint.axis;
    }
    link_poses[joint.child_link] = link_poses[joint.parent_link] * joint.origin * motion;
  }
}

std::vector<Eigen::Isometry3d> forward_kinematics(const RobotModel& model,
                                                  std::span<const double> q) {
  std::vector<Eigen::Isometry3d> poses;
  forward_kinematics(model, q, poses);
  return poses;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> point_jacobian(
    const RobotModel& model, const std::vector<Eigen::Isometry3d>& link_poses, int link,
    const Eigen::Vector3d& point_in_link) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, model.dof_count());
  jac.setZero();
  const Eigen::Vector3d point = link_poses[link] * point_in_link;
  for (int l = link; l > 0;) {
    const auto& joint = model.joints[model.links[l].parent_joint];
    if (joint.dof_index >= 0) {
      // The joint axis is fixed in the child frame.
      const Eigen::Isometry3d& child = link_poses[joint.child_link];
      const Eigen::Vector3d axis = child.linear() * joint.axis;
      if (joint.type == JointType::Revolute) {
        jac.col(joint.dof_index).head<3>() = axis.cross(point - child.translation());
        jac.col(joint.dof_index).tail<3>() = axis;
      } else {
        jac.col(joint.dof_index).head<3>() = axis;
      }
    }
    l = joint.parent_link;
  }
  return jac;
}

}  // namespace fragaria::sim
