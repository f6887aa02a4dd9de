// The picking task: target choice, the grasp in the physics, the reward terms of the
// paper (Section 2.2), termination and truncation.
#include "sim/picking_env.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/input/settings.h"
#include "sim/inverse_kinematics.h"
#include "sim/scene_random.h"

namespace fragaria::sim {
namespace {

// Damping of the reach-in's IK steps (m): keeps the steps bounded near singularities.
constexpr double kReachInDamping = 0.05;
// The reach-in asks for at most this end-effector travel per physics step (m).
constexpr double kReachInStepM = 0.004;
// The reach-in's pre-grasp point: this far back along the approach axis from the fruit,
// so that the open pads clear a 4 cm berry before closing around it.
constexpr double kPreGraspM = 0.06;

}  // namespace

namespace {

// The environment's parameters reach it checked by whoever read them (the settings' one
// validator); a value out of its declared range here is a fault of the caller.
template <class Params>
void require_valid(const char* section, const Params& p) {
  const auto problems = input::section_problems(section, p);
  if (!problems.empty()) throw std::invalid_argument(problems.front().message());
}

}  // namespace

void validate(const EnvParams& p) {
  require_valid(kEnvSection, p);
  validate(p.reward);
  validate(p.grasp);
}

void validate(const RewardParams& p) {
  require_valid(kRewardSection, p);
}

void validate(const GraspParams& p) {
  require_valid(kGraspSection, p);
}

struct PickingEnv::Impl {
  SceneSpec spec;
  EnvParams params;
  std::shared_ptr<const RobotModel> robot;
  SceneSpec episode;
  std::unique_ptr<World> world;
  std::unique_ptr<DlsIk> ik;
  StepResult result;
  std::vector<float> observation;
  int targets = 0;
  int picked = 0;
  int step_index = 0;
  bool over = true;
  bool started = false;
  int target = -1;
  Eigen::Vector3d home_end_effector = Eigen::Vector3d::Zero();
  std::vector<double> q_target, dq;

  void choose_target() {
    const Eigen::Vector3d ee = world->end_effector_position();
    target = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < world->fruit_count(); ++i) {
      if (!episode.fruits[i].ripe || !world->fruit_present(i)) continue;
      if (params.fixed_pick_order) {  // the first remaining in the scene's order
        target = i;
        break;
      }
      const double d = (world->fruit_target_point(i) - ee).squaredNorm();
      if (d < best) {
        best = d;
        target = i;
      }
    }
    world->set_target_fruit(target);
  }

  Eigen::Vector3d target_position() const {
    return target >= 0 ? world->fruit_target_point(target) : Eigen::Vector3d::Zero();
  }

  // d_t: from the end-effector, or the mean of the two fingers' distances.
  double distance_to(const Eigen::Vector3d& point) const {
    if (!params.finger_distance_mean) return (point - world->end_effector_position()).norm();
    return 0.5 * ((point - world->left_finger_point()).norm() +
                  (point - world->right_finger_point()).norm());
  }

  // The authors' plants are one body: a stalk contact becomes a contact with its fruit.
  void stalks_to_fruit() {
    for (Contact& c : result.contacts) {
      if (c.kind != ContactKind::Stalk) continue;
      const int f = c.object_index;
      c.kind = f == target              ? ContactKind::TargetFruit
               : episode.fruits[f].ripe ? ContactKind::OtherRipeFruit
                                        : ContactKind::UnripeFruit;
    }
    // Two contacts of one link may now be the same pair: keep the first.
    auto& cs = result.contacts;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      for (std::size_t j = i + 1; j < cs.size();) {
        if (cs[j].kind == cs[i].kind && cs[j].arm_link == cs[i].arm_link &&
            cs[j].object_index == cs[i].object_index) {
          cs[i].normal_force_n = std::max(cs[i].normal_force_n, cs[j].normal_force_n);
          cs.erase(cs.begin() + static_cast<std::ptrdiff_t>(j));
        } else {
          ++j;
        }
      }
    }
  }

  void write_observation() {
    const auto q = world->arm_joint_positions();
    for (std::size_t i = 0; i < q.size(); ++i) observation[i] = static_cast<float>(q[i]);
    const Eigen::Vector3d t = target_position();
    for (int k = 0; k < 3; ++k) observation[q.size() + k] = static_cast<float>(t[k]);
  }

  void send_home() {
    world->teleport_arm(episode.robot.home_joints, episode.robot.home_finger_opening_m);
    world->set_finger_command(episode.robot.home_finger_opening_m,
                              params.grasp.finger_close_speed_mps, params.grasp.finger_force_n);
  }

  void merge_contacts() {
    for (const Contact& c : world->contacts()) {
      auto same =
          std::find_if(result.contacts.begin(), result.contacts.end(), [&](const Contact& e) {
            return e.kind == c.kind && e.arm_link == c.arm_link && e.object_index == c.object_index;
          });
      if (same == result.contacts.end())
        result.contacts.push_back(c);
      else
        same->normal_force_n = std::max(same->normal_force_n, c.normal_force_n);
    }
  }

  bool finger_holds(int finger_link, const std::vector<Contact>& contacts) const {
    return std::any_of(contacts.begin(), contacts.end(), [&](const Contact& c) {
      return c.arm_link == finger_link && c.object_index == target &&
             (c.kind == ContactKind::TargetFruit || c.kind == ContactKind::Stalk);
    });
  }

  // The grasp in the physics: reach in, close, judge. True if the pick holds.
  bool grasp() {
    const double dt = episode.physics.timestep_s;
    const int link = world->end_effector_link();
    const Eigen::Vector3d point = world->end_effector_point_in_link();
    const Eigen::Matrix3d hold_orientation = world->link_pose(link).linear();
    const int arm_n = world->arm_joint_count();
    const int reach_steps = static_cast<int>(std::lround(params.reach_in_duration_s / dt));
    // Two legs: to the pre-grasp point back along the hand's approach axis (z, towards
    // the fingertips) from the fruit, then along that axis onto the fruit. Coming in
    // along the fingers keeps the pads from sweeping through the fruit sideways.
    const Eigen::Vector3d approach_axis = hold_orientation.col(2);
    Eigen::Vector3d last_ee = world->end_effector_position();
    bool on_axis = false;
    for (int s = 0, leg_steps = 0; s < reach_steps; ++s, ++leg_steps) {
      const Eigen::Vector3d fruit = world->fruit_position(target);
      const Eigen::Vector3d ee = world->end_effector_position();
      const Eigen::Vector3d pre_grasp = fruit - kPreGraspM * approach_axis;
      if (!on_axis && (pre_grasp - ee).norm() < params.reach_in_tolerance_m) {
        on_axis = true;
        leg_steps = 0;
      }
      const Eigen::Vector3d aim = on_axis ? fruit : pre_grasp;
      const Eigen::Vector3d to_aim = aim - ee;
      if (on_axis && to_aim.norm() < params.reach_in_tolerance_m) break;
      const Eigen::Vector3d goal =
          ee + to_aim * std::min(1.0, kReachInStepM / std::max(to_aim.norm(), 1e-9));
      ik->step(world->link_poses(), link, point, goal, &hold_orientation, 0.3, kReachInDamping, dq);
      const auto q = world->arm_joint_positions();
      for (int i = 0; i < arm_n; ++i) q_target[i] = q[i] + dq[i];
      world->set_arm_targets(q_target);
      world->step(1);
      merge_contacts();
      // Blocked: on the first leg go on to the second, on the second stop pushing.
      const Eigen::Vector3d now = world->end_effector_position();
      if (leg_steps > 8 && (now - last_ee).norm() < 0.2 * kReachInStepM) {
        if (on_axis) break;
        on_axis = true;
        leg_steps = 0;
      }
      last_ee = now;
    }
    // Close, the arm held where it is.
    const auto q = world->arm_joint_positions();
    std::copy(q.begin(), q.end(), q_target.begin());
    world->set_arm_targets(q_target);
    world->set_finger_command(0.0, params.grasp.finger_close_speed_mps,
                              params.grasp.finger_force_n);
    const int close_steps =
        std::max(1, static_cast<int>(std::lround(params.grasp.close_duration_s / dt)));
    world->step(close_steps - 1);
    merge_contacts();
    world->step(1);  // the hold is judged on the contacts of the final physics step
    merge_contacts();
    const auto& now = world->contacts();
    bool pads = finger_holds(world->left_finger_link(), now) &&
                finger_holds(world->right_finger_link(), now);
    if (!params.grasp.hold_requires_both_pads) pads = true;
    const double distance = (world->fruit_position(target) - world->end_effector_position()).norm();
    return pads && distance < params.grasp.hold_radius_m;
  }

  void pick(int fruit, double angle_error) {
    result.picked_fruits.push_back(fruit);
    result.pick_angle_errors_rad.push_back(angle_error);
    ++result.picks;
    ++picked;
    world->remove_fruit(fruit);
  }
};

PickingEnv::PickingEnv(const SceneSpec& spec, const EnvParams& params, std::uint64_t run_seed)
    : impl_(std::make_unique<Impl>()) {
  validate(params);
  Impl& e = *impl_;
  e.spec = spec.randomisation.layout_per_run ? draw_layout(spec, run_seed) : spec;
  e.params = params;
  std::filesystem::path urdf(spec.robot.urdf);
  if (urdf.is_relative()) {
    const auto dir = spec.source_path.empty()
                         ? std::filesystem::current_path()
                         : std::filesystem::path(spec.source_path).parent_path();
    urdf = dir / urdf;
  }
  e.robot = std::make_shared<RobotModel>(load_urdf(urdf.string()));
  e.targets = spec.ripe_count();
  // A first world to size everything (and to fail early on bad meshes).
  e.episode = spec;
  e.world = std::make_unique<World>(e.episode, e.robot);
  const auto arm = e.world->arm_dof_indices();
  e.ik = std::make_unique<DlsIk>(*e.robot, std::vector<int>(arm.begin(), arm.end()));
  e.observation.assign(e.world->arm_joint_count() + 3, 0.0f);
  e.q_target.assign(e.world->arm_joint_count(), 0.0);
  e.dq.assign(e.world->arm_joint_count(), 0.0);
  e.result.observation = e.observation;
  e.result.contacts.reserve(64);
  e.result.pick_angle_errors_rad.reserve(e.targets + 1);
  e.result.picked_fruits.reserve(e.targets + 1);
}

PickingEnv::~PickingEnv() = default;

int PickingEnv::observation_size() const {
  return static_cast<int>(impl_->observation.size());
}
int PickingEnv::action_size() const {
  return impl_->world->arm_joint_count();
}
int PickingEnv::target_count() const {
  return impl_->targets;
}

const std::vector<float>& PickingEnv::reset(std::uint64_t seed) {
  Impl& e = *impl_;
  e.episode = randomise(e.spec, seed);
  // A fresh Bullet world: nothing of earlier episodes (caches, warm starts, broadphase
  // pair order) can leak into this one.
  e.world.reset();
  e.world = std::make_unique<World>(e.episode, e.robot);
  e.world->set_finger_command(e.episode.robot.home_finger_opening_m,
                              e.params.grasp.finger_close_speed_mps, e.params.grasp.finger_force_n);
  e.home_end_effector = e.world->end_effector_position();
  e.picked = 0;
  e.step_index = 0;
  e.over = false;
  e.started = true;
  e.choose_target();
  e.write_observation();
  e.result = StepResult{};
  e.result.observation = e.observation;
  e.result.contacts.reserve(64);
  e.result.pick_angle_errors_rad.reserve(e.targets + 1);
  e.result.picked_fruits.reserve(e.targets + 1);
  e.result.target_index = e.target;
  e.result.target_m = e.target_position();
  e.result.end_effector_m = e.home_end_effector;
  return e.observation;
}

const StepResult& PickingEnv::step(std::span<const float> action) {
  Impl& e = *impl_;
  if (!e.started) throw std::logic_error("PickingEnv::step before reset");
  World& w = *e.world;
  StepResult& r = e.result;
  const RewardParams& rp = e.params.reward;
  const GraspParams& gp = e.params.grasp;

  r.terms = RewardTerms{};
  r.factors = RewardFactors{};
  r.factors.steps = 1;
  r.collision_count = 0;
  r.picks = 0;
  r.pick_angle_errors_rad.clear();
  r.picked_fruits.clear();
  r.contacts.clear();
  r.grasp_attempted = false;
  r.failed_grasp = false;
  r.terminated = r.truncated = r.success = r.final_grasp_correct = false;
  r.step_index = ++e.step_index;

  // Joint increments, clipped, added to the current angles (the World clips to limits).
  const auto q = w.arm_joint_positions();
  const int n = w.arm_joint_count();
  for (int i = 0; i < n; ++i) {
    double a = i < static_cast<int>(action.size()) ? static_cast<double>(action[i]) : 0.0;
    if (!std::isfinite(a)) a = 0.0;
    a = std::clamp(a, -e.params.action_limit_rad, e.params.action_limit_rad);
    e.q_target[i] = q[i] + a;
  }
  w.set_arm_targets(e.q_target);
  const int substeps = e.episode.physics.substeps_per_action;
  if (e.params.contacts_last_substep) {
    w.step(substeps - 1);  // the same physics; only the last step's contacts are kept
    w.step(1);
  } else {
    w.step(substeps);
  }
  e.merge_contacts();

  const int target_during_step = e.target;
  r.end_effector_m = w.end_effector_position();
  const Eigen::Vector3d target_now = e.target_position();
  r.distance_m = e.target >= 0 ? e.distance_to(target_now) : 0.0;
  r.angle_error_rad = angle_error_rad(w.finger_orientation());

  // r_dis (Eq. 2) for the state the action reached.
  if (e.target >= 0) {
    DistanceInputs in;
    in.distance_m = r.distance_m;
    in.target_z_m = target_now.z();
    in.end_effector_z_m = r.end_effector_m.z();
    in.highest_finger_z_m = std::max(w.left_finger_point().z(), w.right_finger_point().z());
    in.angle_error_rad = r.angle_error_rad;
    in.finger_height_difference_m = w.finger_height_difference_m();
    r.terms.distance = reward_distance(in, rp);
    RewardFactors& f = r.factors;
    f.distance_steps = 1;
    f.distance_m = in.distance_m;
    f.distance_sq_m2 = in.distance_m * in.distance_m;
    f.below_target_m = std::max(in.target_z_m - in.end_effector_z_m, 0.0);
    f.below_target_highest_finger_m = std::max(in.target_z_m - in.highest_finger_z_m, 0.0);
    f.angle_rad = in.angle_error_rad;
    f.angle_sq_rad2 = in.angle_error_rad * in.angle_error_rad;
  }

  // The authors' truncation: the step returns after r_dis and r_tru.
  if (e.params.truncation_returns_early && e.step_index >= e.params.max_steps) {
    r.picked_total = e.picked;
    r.truncated = true;
    r.terminated = e.params.truncation_terminates;
    r.terms.truncation = reward_truncation(true, rp);
    r.reward = r.terms.total();
    r.factors.ending_steps = 1;
    e.over = true;
    r.final_grasp_correct = target_during_step >= 0 && r.distance_m < gp.grasp_radius_m &&
                            r.angle_error_rad < gp.angle_error_limit_rad;
    r.target_index = e.target;
    r.target_m = e.target_position();
    e.write_observation();
    std::copy(e.observation.begin(), e.observation.end(), r.observation.begin());
    return r;
  }
  if (e.target >= 0) {
    const double level = w.finger_height_difference_m();
    r.terms.distance += reward_finger_level(level, rp);
    r.factors.finger_level_steps = 1;
    r.factors.finger_level_sq_m2 = level * level;
  }

  // The authors' -5: a stalk touched by an arm link other than the hand and the fingers.
  bool stalk_touched_by_arm = false;
  for (const Contact& c : r.contacts)
    stalk_touched_by_arm = stalk_touched_by_arm ||
                           (c.kind == ContactKind::Stalk && !w.is_hand_link(c.arm_link));
  if (e.params.stalk_part_of_fruit) e.stalks_to_fruit();

  bool sent_home = false;
  // Authors' code: touching another ripe fruit takes it away as a pick.
  if (rp.touch_picks_ripe) {
    for (const Contact& c : r.contacts) {
      if (c.kind != ContactKind::OtherRipeFruit || !w.fruit_present(c.object_index)) continue;
      r.terms.success += touch_pick_reward(e.picked, rp);
      r.factors.other_success += touch_pick_reward(e.picked, rp);
      e.pick(c.object_index, r.angle_error_rad);
      sent_home = true;
      if (rp.touch_pick_first_only) break;
    }
  }

  // The grasp judgment area: distance and angle (Eq. 1).
  bool last_grasp_held = false;
  if (!sent_home && e.target >= 0 && r.distance_m < gp.grasp_radius_m &&
      r.angle_error_rad < gp.angle_error_limit_rad) {
    r.grasp_attempted = true;
    const double angle_at_grasp = r.angle_error_rad;
    bool held = false;
    if (gp.instant) {
      // The authors' grasp: the fingers shut at once, d measured again.
      w.teleport_fingers(0.0);
      held = e.distance_to(e.target_position()) < gp.hold_radius_m;
    } else {
      held = e.grasp();
    }
    if (held) {
      r.terms.success += success_reward(e.picked, rp);
      ++r.factors.picks;
      r.factors.pick_ordinals += e.picked + 1;
      e.pick(e.target, angle_at_grasp);
      last_grasp_held = true;
      sent_home = true;
    } else {
      r.failed_grasp = true;
      r.terms.success += failed_grasp_reward(e.picked, rp);
      r.factors.other_success += failed_grasp_reward(e.picked, rp);
    }
  }

  if (sent_home) {
    e.send_home();
    e.choose_target();
    if (e.target >= 0) {
      const double home = home_distance_reward((e.target_position() - e.home_end_effector).norm(), rp);
      r.terms.success += home;
      r.factors.other_success += home;
    }
  }

  r.terms.collision = reward_collision(r.contacts, target_during_step, rp);
  r.collision_count = collision_count(r.contacts, target_during_step, rp);
  if (stalk_touched_by_arm && !r.failed_grasp) r.terms.collision -= rp.stalk_touch_by_arm_penalty;

  r.picked_total = e.picked;
  r.success = e.picked >= e.targets;
  r.terminated = r.success || r.failed_grasp;
  r.truncated = !r.terminated && e.step_index >= e.params.max_steps;
  const bool ends = r.terminated || r.truncated;
  if (r.truncated && e.params.truncation_terminates) r.terminated = true;
  r.terms.truncation = reward_truncation(ends, rp);
  r.factors.ending_steps = ends ? 1 : 0;
  r.reward = r.terms.total();
  e.over = ends;
  if (ends)
    r.final_grasp_correct =
        last_grasp_held || r.success ||
        (!r.failed_grasp && target_during_step >= 0 && r.distance_m < gp.grasp_radius_m &&
         r.angle_error_rad < gp.angle_error_limit_rad);

  r.target_index = e.target;
  r.target_m = e.target_position();
  e.write_observation();
  std::copy(e.observation.begin(), e.observation.end(), r.observation.begin());
  return r;
}

void PickingEnv::set_reward_params(const RewardParams& p) {
  validate(p);
  impl_->params.reward = p;
}

void PickingEnv::set_grasp_params(const GraspParams& p) {
  validate(p);
  impl_->params.grasp = p;
}

const EnvParams& PickingEnv::params() const {
  return impl_->params;
}
const SceneSpec& PickingEnv::scene() const {
  return impl_->spec;
}
const SceneSpec& PickingEnv::episode_scene() const {
  return impl_->episode;
}
const World& PickingEnv::world() const {
  return *impl_->world;
}
const StepResult& PickingEnv::last_step() const {
  return impl_->result;
}
bool PickingEnv::episode_over() const {
  return impl_->over;
}

}  // namespace fragaria::sim
