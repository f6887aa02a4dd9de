// Parameters of the learners, one struct per concern, defaults = what the paper ran
// (stable-baselines3 / sb3-contrib defaults with the paper's 4 x 256 networks; see
// shared/facts/paper-setup.md, "Learning").
//
// Each struct declares its settings once, beside the fields, with for_each_field (keys are
// snake_case; range, unit, live and what it applies to: sim/input/setting.h describes the form);
// AgentConfig gathers them and names their sections with for_each_section:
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
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("batch_size", s.batch_size).range(1, 65536).label("batch size")
        .doc("transitions per minibatch");
    v.field("gamma", s.gamma).above(0.0).max(1.0).label("gamma").doc("discount factor");
    v.field("learning_rate", s.learning_rate).above(0.0).max(1.0).live()
        .variants({"tqc", "tqc+dl2", "tqc+gfwn", "drfw-tqc", "sac"}).label("learning rate")
        .doc("Adam's step size for actor, critics and entropy coefficient");
    v.field("buffer_size", s.buffer_size).range(1, 1e8, "a larger replay buffer would not fit in "
                                                      "this machine's memory")
        .unit("transitions").label("buffer size").doc("replay buffer capacity");
    v.field("learning_starts", s.learning_starts).range(0, 1e9).unit("steps")
        .label("learning starts").doc("uniform random actions and no updates before this many steps");
    v.field("tau", s.tau).above(0.0).max(1.0).live().label("tau")
        .doc("Polyak coefficient of the target networks");
    v.field("train_freq", s.train_freq).range(1, 1e6).unit("steps").label("train freq")
        .doc("environment steps between update rounds");
    v.field("gradient_steps", s.gradient_steps).range(0, 1000).label("gradient steps")
        .doc("updates per round");
    v.field("hidden_layers", s.hidden_layers).range(1, 32, "deeper networks would not fit in "
                                                           "this machine's memory")
        .label("hidden layers").doc("hidden layers of actor and critics");
    v.field("hidden_units", s.hidden_units).range(1, 4096, "wider layers would not fit in this "
                                                           "machine's memory")
        .label("hidden units").doc("width of every hidden layer");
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
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("n_critics", s.n_critics).range(1, 16).label("critics").doc("critic networks");
    v.field("n_quantiles", s.n_quantiles).range(2, 1000, "more quantiles would not fit in this "
                                                         "machine's memory")
        .label("quantiles").doc("M, quantiles per critic");
    v.field("drop_per_critic", s.drop_per_critic).range(0, 999).label("dropped per critic")
        .doc("d, top quantiles dropped per critic from the pooled target");
    v.field("auto_target_entropy", s.auto_target_entropy).live().label("auto target entropy")
        .doc("target entropy -|A| (false: target_entropy)");
    v.field("target_entropy", s.target_entropy).range(-1000.0, 1000.0).live()
        .applies_unless(s.auto_target_entropy).label("target entropy")
        .doc("the entropy the coefficient is tuned towards");
    v.field("initial_alpha", s.initial_alpha).above(0.0).max(1000.0).label("initial alpha")
        .doc("entropy coefficient at the start, then learned (Eq. 7)");
    v.field("huber_kappa", s.huber_kappa).above(0.0).max(1000.0).label("Huber kappa")
        .doc("threshold of the Huber loss (Eq. 15)");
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
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("enabled", s.enabled).set_by_variant().label("GFWN")
        .doc("the actor has a GFWN layer (tqc+gfwn, drfw-tqc)");
    v.field("groups", s.groups).range(1, 4096).live().applies_if(s.enabled)
        .label("K (GFWN groups)").doc("K, feature groups of the GFWN layer (Fig. 9: 4 is best)");
    v.field("norm_groups", s.norm_groups).range(0, 4096).live().applies_if(s.enabled)
        .label("GroupNorm groups").doc("GroupNorm groups inside each feature group (0: K)");
  }
};

/// Dynamic L2 regularisation of the quantile spread (Eqs. 16 to 18):
/// lambda(t) = max(0, lambda0 (1 - t / T)), t = environment steps so far.
struct Dl2Params {
  bool enabled = false;  // set by the variants tqc+dl2 and drfw-tqc
  double lambda0 = 1e-3;
  double horizon_steps = 100'000;  // T

  template <class V>
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("enabled", s.enabled).set_by_variant().label("DL2")
        .doc("the critics' loss has the Dynamic L2 term (tqc+dl2, drfw-tqc)");
    v.field("lambda0", s.lambda0).range(0.0, 1.0).live().applies_if(s.enabled)
        .label("lambda0 (DL2)").doc("lambda at step 0 (Eq. 18)");
    v.field("horizon_steps", s.horizon_steps).whole().range(1.0, 1e9).unit("steps").live()
        .applies_if(s.enabled).label("T (DL2 steps)").doc("T, the step at which lambda reaches 0 (Eq. 18)");
  }
};

/// Soft Actor-Critic with clipped double-Q targets and a learned entropy coefficient.
struct SacParams {
  int n_critics = 2;
  bool auto_target_entropy = true;
  double target_entropy = -7.0;
  double initial_alpha = 1.0;

  template <class V>
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("n_critics", s.n_critics).range(1, 16).label("critics").doc("critic networks");
    v.field("auto_target_entropy", s.auto_target_entropy).live().label("auto target entropy")
        .doc("target entropy -|A| (false: target_entropy)");
    v.field("target_entropy", s.target_entropy).range(-1000.0, 1000.0).live()
        .applies_unless(s.auto_target_entropy).label("target entropy")
        .doc("the entropy the coefficient is tuned towards");
    v.field("initial_alpha", s.initial_alpha).above(0.0).max(1000.0).label("initial alpha")
        .doc("entropy coefficient at the start, then learned");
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
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("learning_rate", s.learning_rate).above(0.0).max(1.0).live().label("learning rate")
        .doc("Adam's step size for DDPG's actor and critic");
    v.field("noise", s.noise).one_of({"none", "gaussian", "ou"}).label("noise")
        .doc("exploration noise: none, gaussian or ou (Ornstein-Uhlenbeck)");
    v.field("noise_sigma", s.noise_sigma).range(0.0, 10.0).live().label("noise sigma")
        .doc("noise scale in the normalised action space [-1, 1]");
    v.field("ou_theta", s.ou_theta).range(0.0, 100.0).label("OU theta")
        .doc("mean reversion of the Ornstein-Uhlenbeck noise");
    v.field("ou_dt", s.ou_dt).above(0.0).max(1.0).label("OU dt")
        .doc("time step of the Ornstein-Uhlenbeck noise");
  }
};

/// The GFWN layer's shape rule: K divides hidden_units, and the GroupNorm group count
/// (norm_groups, 0 = K) divides hidden_units / K. "" when it holds, else what is expected,
/// with the values that would do. K and norm_groups are at least 1 and 0.
inline std::string gfwn_shape_problem(int hidden_units, int groups, int norm_groups) {
  const auto fits = [hidden_units](int k, int norm) {
    return hidden_units % k == 0 && (hidden_units / k) % (norm > 0 ? norm : k) == 0;
  };
  if (fits(groups, norm_groups)) return "";
  std::string ks, norms;
  for (int k = 1; k <= hidden_units; ++k) {
    if (fits(k, norm_groups)) ks += (ks.empty() ? "" : ", ") + std::to_string(k);
  }
  if (hidden_units % groups == 0) {
    for (int n = 0; n <= hidden_units / groups; ++n) {
      if (fits(groups, n)) norms += (norms.empty() ? "" : ", ") + std::to_string(n);
    }
  }
  const std::string h = std::to_string(hidden_units);
  std::string s = "expected K dividing agent.hidden_units = " + h +
                  " and gfwn.norm_groups (0: K) dividing " + h + " / K: with norm_groups = " +
                  std::to_string(norm_groups) + ", K is one of " + (ks.empty() ? "none" : ks);
  if (!norms.empty()) {
    s += "; with K = " + std::to_string(groups) + ", norm_groups is one of " + norms;
  }
  return s;
}

/// Everything an agent is built from.
struct AgentConfig {
  OffPolicyParams common;
  TqcParams tqc;
  GfwnParams gfwn;
  Dl2Params dl2;
  SacParams sac;
  DdpgParams ddpg;

  /// The sections ([agent], [tqc], ...), which variants each applies to, and the rules
  /// between their settings (sim/input/setting.h).
  template <class V>
  void for_each_section(V& v) {
    sections(*this, v);
  }
  template <class V>
  void for_each_section(V& v) const {
    sections(*this, v);
  }

 private:
  template <class Self, class V>
  static void sections(Self& c, V& v) {
    v.section("agent", c.common);
    v.section("tqc", c.tqc).variants({"tqc", "tqc+dl2", "tqc+gfwn", "drfw-tqc"});
    v.section("gfwn", c.gfwn);
    v.section("dl2", c.dl2);
    v.section("sac", c.sac).variants({"sac"});
    v.section("ddpg", c.ddpg).variants({"ddpg"});
    v.rule({"gfwn.groups", "gfwn.norm_groups", "agent.hidden_units"}, [&c] {
      return c.gfwn.enabled ? gfwn_shape_problem(c.common.hidden_units, c.gfwn.groups,
                                                 c.gfwn.norm_groups)
                            : std::string();
    });
    v.rule({"tqc.drop_per_critic", "tqc.n_quantiles"}, [&c] {
      return c.tqc.drop_per_critic < c.tqc.n_quantiles
                 ? std::string()
                 : "expected fewer than tqc.n_quantiles = " + std::to_string(c.tqc.n_quantiles);
    });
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
