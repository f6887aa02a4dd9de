// Parameters of the learners, one struct per concern, defaults = what the paper ran
// (stable-baselines3 / sb3-contrib defaults with the paper's 4 x 256 networks; see
// shared/facts/paper-setup.md, "Learning").
//
// Each struct exposes its fields with for_each_field (keys are snake_case); AgentConfig
// gathers them and names their sections with for_each_section:
//   [agent] common off-policy settings, [tqc], [gfwn], [dl2], [sac], [ddpg].
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl::agents {

/// Settings shared by every off-policy learner.
struct OffPolicyParams {
  int batch_size = 256;
  double gamma = 0.99;
  double learning_rate = 3e-4;  // Adam, for actor, critics and entropy coefficient
  int buffer_size = 1'000'000;
  int learning_starts = 100;  // uniform random actions and no updates before this many steps
  double tau = 0.005;         // Polyak coefficient of the target networks
  int train_freq = 1;         // environment steps between update rounds
  int gradient_steps = 1;     // updates per round
  int hidden_layers = 4;      // actor and critics
  int hidden_units = 256;

  template <class V>
  void for_each_field(V&& v) {
    v("batch_size", batch_size);
    v("gamma", gamma);
    v("learning_rate", learning_rate);
    v("buffer_size", buffer_size);
    v("learning_starts", learning_starts);
    v("tau", tau);
    v("train_freq", train_freq);
    v("gradient_steps", gradient_steps);
    v("hidden_layers", hidden_layers);
    v("hidden_units", hidden_units);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<OffPolicyParams*>(this)->for_each_field(v);
  }
};

/// Truncated Quantile Critics (Eqs. 7 to 15).
struct TqcParams {
  int n_critics = 2;
  int n_quantiles = 25;             // M per critic
  int drop_per_critic = 2;          // d: top quantiles dropped per critic from the pooled target
  bool auto_target_entropy = true;  // target entropy -|A| when true
  double target_entropy = -7.0;     // used when auto_target_entropy is false
  double initial_alpha = 1.0;       // entropy coefficient, learned (Eq. 7)
  double huber_kappa = 1.0;         // delta of the Huber loss (Eq. 15)

  template <class V>
  void for_each_field(V&& v) {
    v("n_critics", n_critics);
    v("n_quantiles", n_quantiles);
    v("drop_per_critic", drop_per_critic);
    v("auto_target_entropy", auto_target_entropy);
    v("target_entropy", target_entropy);
    v("initial_alpha", initial_alpha);
    v("huber_kappa", huber_kappa);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<TqcParams*>(this)->for_each_field(v);
  }
};

/// Group-wise feature weighting in the actor (Section 2.4.2), after the second hidden layer.
struct GfwnParams {
  bool enabled = false;  // set by the variants tqc+gfwn and drfw-tqc
  int groups = 4;        // K; the paper's best (Fig. 9); must divide hidden_units
  int norm_groups = 0;   // GroupNorm groups inside each group; 0 = K, as the authors ran it

  /// The effective GroupNorm group count (norm_groups, or K when 0).
  int effective_norm_groups() const { return norm_groups > 0 ? norm_groups : groups; }

  template <class V>
  void for_each_field(V&& v) {
    v("enabled", enabled);
    v("groups", groups);
    v("norm_groups", norm_groups);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<GfwnParams*>(this)->for_each_field(v);
  }
};

/// Dynamic L2 regularisation of the quantile spread (Eqs. 16 to 18):
/// lambda(t) = max(0, lambda0 (1 - t / T)), t = environment steps so far.
struct Dl2Params {
  bool enabled = false;  // set by the variants tqc+dl2 and drfw-tqc
  double lambda0 = 1e-3;
  double horizon_steps = 100'000;  // T

  template <class V>
  void for_each_field(V&& v) {
    v("enabled", enabled);
    v("lambda0", lambda0);
    v("horizon_steps", horizon_steps);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<Dl2Params*>(this)->for_each_field(v);
  }
};

/// Soft Actor-Critic with clipped double-Q targets and a learned entropy coefficient.
struct SacParams {
  int n_critics = 2;
  bool auto_target_entropy = true;
  double target_entropy = -7.0;
  double initial_alpha = 1.0;

  template <class V>
  void for_each_field(V&& v) {
    v("n_critics", n_critics);
    v("auto_target_entropy", auto_target_entropy);
    v("target_entropy", target_entropy);
    v("initial_alpha", initial_alpha);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<SacParams*>(this)->for_each_field(v);
  }
};

/// DDPG (stable-baselines3's: TD3 with one critic, no policy delay, no target smoothing).
struct DdpgParams {
  double learning_rate = 1e-3;  // replaces the common learning rate for DDPG
  std::string noise = "none";   // none | gaussian | ou (Ornstein-Uhlenbeck)
  double noise_sigma = 0.1;     // in the normalised action space [-1, 1]
  double ou_theta = 0.15;
  double ou_dt = 1e-2;

  template <class V>
  void for_each_field(V&& v) {
    v("learning_rate", learning_rate);
    v("noise", noise);
    v("noise_sigma", noise_sigma);
    v("ou_theta", ou_theta);
    v("ou_dt", ou_dt);
  }
  template <class V>
  void for_each_field(V&& v) const {
    const_cast<DdpgParams*>(this)->for_each_field(v);
  }
};

/// Everything an agent is built from.
struct AgentConfig {
  OffPolicyParams common;
  TqcParams tqc;
  GfwnParams gfwn;
  Dl2Params dl2;
  SacParams sac;
  DdpgParams ddpg;

  template <class V>
  void for_each_section(V&& v) {
    v("agent", common);
    v("tqc", tqc);
    v("gfwn", gfwn);
    v("dl2", dl2);
    v("sac", sac);
    v("ddpg", ddpg);
  }
  template <class V>
  void for_each_section(V&& v) const {
    const_cast<AgentConfig*>(this)->for_each_section(v);
  }
};

/// The variant names: tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac, ddpg.
const std::vector<std::string>& variant_names();
/// Defaults with the flags the variant implies (gfwn.enabled, dl2.enabled). Throws
/// std::invalid_argument naming the valid variants for an unknown name.
AgentConfig config_for_variant(std::string_view variant);
/// Applies the flags of `variant` to an existing configuration (keeps every other value).
void apply_variant_flags(std::string_view variant, AgentConfig& config);
/// Checks ranges (batch > 0, 0 < gamma <= 1, K divides hidden_units, ...); throws
/// std::invalid_argument naming "section.key", the value and what was expected.
void validate(const AgentConfig& config, int act_dim);

}  // namespace fragaria::rl::agents
