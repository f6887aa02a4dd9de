// Adam with PyTorch's semantics and Polyak averaging of target networks.
#pragma once

#include "rl/nn/layers.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace fragaria::rl::nn {

class BinaryWriter;
class BinaryReader;

/// torch.optim.Adam (no weight decay, no amsgrad): per parameter
///   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,  t += 1,
///   p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps).
/// Each parameter has its own step count, as in PyTorch, so a parameter that joins later
/// (a rebuilt GFWN) starts its bias correction from zero.
class Adam {
 public:
  Adam() = default;
  explicit Adam(double learning_rate, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-8);

  /// Binds the parameters to optimise. State (moments, step) of a parameter already bound
  /// (same value pointer) is kept; new parameters start with zero state.
  void bind(const std::vector<ParamView>& params);
  /// One step using the gradients currently stored in the bound parameters.
  void step();
  /// The same step for the bound parameters first .. last - 1 only (each parameter's step is
  /// independent of the others', so ranges may be stepped in any order or concurrently).
  void step(std::size_t first, std::size_t last);
  /// step() in parts that may run at once, one per thread: begin_step(), then step_part(p,
  /// parts) for every p in 0 .. parts - 1. The bound parameters' elements, taken in order, are
  /// cut into `parts` nearly equal shares along the chunks step() works in, so that the floats
  /// are those of step(). `added[s][i]`, when given, is one more gradient of parameter i (a
  /// layer's gradient slot s + 1), added into its stored gradient chunk by chunk, in slot
  /// order, just before the chunk's step: a layer's add_gradient_slots() and step() in one
  /// pass, while the chunk is in the cache.
  void begin_step();
  void step_part(int part, int parts, const std::vector<std::vector<Matrix*>>& added = {});

  double learning_rate() const { return learning_rate_; }
  void set_learning_rate(double lr) { learning_rate_ = lr; }
  const std::vector<ParamView>& params() const { return params_; }
  /// State of parameter i (for inspection).
  const Matrix& exp_avg(std::size_t i) const { return state_[i].m; }
  std::int64_t step_count(std::size_t i) const { return state_[i].step; }

  /// Moments and step counts (named after the parameters; shapes checked on load).
  void save(BinaryWriter& out, const std::string& prefix) const;
  void load(BinaryReader& in, const std::string& prefix);

 private:
  struct State {
    Matrix m, v;
    std::int64_t step = 0;
  };
  // The factors of parameter i's step at its current step count.
  struct Factors {
    float beta1, beta2, step_size, inv_sqrt_bc2, eps;
  };
  Factors factors(std::size_t i) const;
  // Parameter i's elements at .. at + n - 1, its step count already advanced.
  void step_chunk(std::size_t i, Eigen::Index at, Eigen::Index n, const Factors& f);
  double learning_rate_ = 3e-4, beta1_ = 0.9, beta2_ = 0.999, eps_ = 1e-8;
  std::vector<ParamView> params_;
  std::vector<State> state_;
};

/// target = (1 - tau) target + tau source, parameter by parameter (shapes must match).
void polyak_update(std::span<const ParamView> source, std::span<const ParamView> target,
                   double tau);
/// target = source, parameter by parameter.
void copy_parameters(const std::vector<ParamView>& source, const std::vector<ParamView>& target);
/// True when no parameter holds a NaN or infinity.
bool all_finite(const std::vector<ParamView>& params);

}  // namespace fragaria::rl::nn
