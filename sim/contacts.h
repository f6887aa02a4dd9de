// Contacts of the arm with the scene, classified by what was touched. The world
// produces them each step; the reward (sim/reward.h) and the logs consume them.
// Plain values, no Bullet.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace fragaria::sim {

// What a contact of the arm (or hand, or finger) touched.
enum class ContactKind : std::uint8_t {
  TargetFruit,     // the current target's body
  OtherRipeFruit,  // a ripe fruit that is not the current target
  UnripeFruit,
  Stalk,  // any fruit's stalk; Contact::object_index says whose
  Leaf,
  Ridge,
  Floor,
  SelfCollision,  // one arm link against another (not adjacent ones)
};
inline constexpr int kContactKindCount = 8;

// snake_case names, as written in logs and contacts.csv.
constexpr std::string_view contact_kind_name(ContactKind kind) {
  switch (kind) {
    case ContactKind::TargetFruit:
      return "target_fruit";
    case ContactKind::OtherRipeFruit:
      return "other_ripe_fruit";
    case ContactKind::UnripeFruit:
      return "unripe_fruit";
    case ContactKind::Stalk:
      return "stalk";
    case ContactKind::Leaf:
      return "leaf";
    case ContactKind::Ridge:
      return "ridge";
    case ContactKind::Floor:
      return "floor";
    case ContactKind::SelfCollision:
      return "self_collision";
  }
  return "unknown";
}

// One touched object in one step (several contact points with the same pair of
// bodies are reported once).
struct Contact {
  ContactKind kind = ContactKind::Floor;
  int arm_link = -1;      // the arm's link that touched (URDF link index of the world)
  int object_index = -1;  // fruit kinds and Stalk: index in SceneSpec::fruits; Leaf: index in
                          // SceneSpec::leaves; SelfCollision: the other arm link; else -1
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // a contact point, world frame
  double normal_force_n = 0.0;                           // summed over the pair's points
};

}  // namespace fragaria::sim
