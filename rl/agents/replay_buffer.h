// Fixed-capacity replay buffer: a ring of float32 columns with uniform sampling.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <random>
#include <span>
#include <vector>

namespace fragaria::rl::agents {

/// One sampled minibatch, batch-major (row i is transition i). Sized once, then reused.
struct Batch {
  Eigen::MatrixXf obs, actions, next_obs;  // (batch x obs_dim), (batch x act_dim), ...
  Eigen::MatrixXf rewards, terminated;     // (batch x 1); terminated is 0 or 1
};

/// Transitions are stored as given (the environment's action, not a normalised one).
/// `terminated` is the only thing that stops bootstrapping: a truncated episode passes false.
class ReplayBuffer {
 public:
  ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim, std::uint64_t seed = 0);

  void add(std::span<const float> obs, std::span<const float> action, float reward,
           std::span<const float> next_obs, bool terminated);
  /// Uniform sample with replacement of batch_size stored transitions (size() must be > 0),
  /// from the buffer's own generator; out is resized only when its shape differs.
  void sample(int batch_size, Batch& out) const;
  /// sample() in two steps, so that threads can share the copying: pick() makes the
  /// generator's draws of sample() (the batch's rows into `picked`) and sizes out; gather()
  /// copies batch rows first .. last - 1 of them into out. The same batch as sample().
  void pick(int batch_size, std::vector<std::size_t>& picked, Batch& out) const;
  void gather(const std::vector<std::size_t>& picked, Eigen::Index first, Eigen::Index last,
              Batch& out) const;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  void reseed(std::uint64_t seed) { rng_.seed(seed); }

  /// Everything: contents, write position, generator state. load throws
  /// std::invalid_argument if the stream is not a buffer of the same dimensions; a buffer
  /// with a different capacity is accepted when its contents fit (the transfer strategy).
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  std::size_t capacity_, size_ = 0, next_ = 0;
  int obs_dim_, act_dim_;
  // Row-major so that one transition is contiguous; batch rows are gathered from it.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> obs_, actions_, next_obs_;
  Eigen::VectorXf rewards_, terminated_;
  mutable std::mt19937_64 rng_;
  mutable std::vector<std::size_t> picked_;  // sample()'s rows
};

}  // namespace fragaria::rl::agents
