// Replay buffer (see replay_buffer.h).
#include "rl/agents/replay_buffer.h"

#include "rl/nn/serialize.h"

#include <stdexcept>
#include <string>

namespace fragaria::rl::agents {

ReplayBuffer::ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim, std::uint64_t seed)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim), rng_(seed) {
  if (capacity == 0 || obs_dim < 1 || act_dim < 1)
    throw std::invalid_argument("replay buffer: capacity " + std::to_string(capacity) +
                                ", obs_dim " + std::to_string(obs_dim) + ", act_dim " +
                                std::to_string(act_dim) + ": expected all positive");
  const auto rows = static_cast<Eigen::Index>(capacity);
  obs_.resize(rows, obs_dim);
  actions_.resize(rows, act_dim);
  next_obs_.resize(rows, obs_dim);
  rewards_.resize(rows);
  terminated_.resize(rows);
}

void ReplayBuffer::add(std::span<const float> obs, std::span<const float> action, float reward,
                       std::span<const float> next_obs, bool terminated) {
  const auto row = static_cast<Eigen::Index>(next_);
  for (int i = 0; i < obs_dim_; ++i) obs_(row, i) = obs[i];
  for (int i = 0; i < act_dim_; ++i) actions_(row, i) = action[i];
  for (int i = 0; i < obs_dim_; ++i) next_obs_(row, i) = next_obs[i];
  rewards_(row) = reward;
  terminated_(row) = terminated ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::sample(int batch_size, Batch& out) const {
  pick(batch_size, picked_, out);
  gather(picked_, 0, batch_size, out);
}

void ReplayBuffer::pick(int batch_size, std::vector<std::size_t>& picked, Batch& out) const {
  auto shape = [batch_size](Eigen::MatrixXf& m, int cols) {
    if (m.rows() != batch_size || m.cols() != cols) m.resize(batch_size, cols);
  };
  shape(out.obs, obs_dim_);
  shape(out.actions, act_dim_);
  shape(out.next_obs, obs_dim_);
  shape(out.rewards, 1);
  shape(out.terminated, 1);
  picked.resize(static_cast<std::size_t>(batch_size));
  std::uniform_int_distribution<std::size_t> draw(0, size_ - 1);
  for (std::size_t& row : picked) row = draw(rng_);
}

void ReplayBuffer::gather(const std::vector<std::size_t>& picked, Eigen::Index first,
                          Eigen::Index last, Batch& out) const {
  for (Eigen::Index b = first; b < last; ++b) {
    const auto row = static_cast<Eigen::Index>(picked[static_cast<std::size_t>(b)]);
    out.obs.row(b) = obs_.row(row);
    out.actions.row(b) = actions_.row(row);
    out.next_obs.row(b) = next_obs_.row(row);
    out.rewards(b, 0) = rewards_(row);
    out.terminated(b, 0) = terminated_(row);
  }
}

void ReplayBuffer::save(std::ostream& out) const {
  nn::BinaryWriter w(out, "replay");
  w.i64("obs_dim", obs_dim_);
  w.i64("act_dim", act_dim_);
  w.i64("capacity", static_cast<std::int64_t>(capacity_));
  w.i64("size", static_cast<std::int64_t>(size_));
  w.i64("next", static_cast<std::int64_t>(next_));
  const auto rows = static_cast<std::int64_t>(size_);
  // Only the filled rows: they are rows 0..size-1 of the ring in both cases (not yet full:
  // filled from 0; full: every row).
  w.floats("obs", obs_.data(), rows, obs_dim_);
  w.floats("actions", actions_.data(), rows, act_dim_);
  w.floats("next_obs", next_obs_.data(), rows, obs_dim_);
  w.floats("rewards", rewards_.data(), rows, 1);
  w.floats("terminated", terminated_.data(), rows, 1);
  w.rng("rng", rng_);
  if (!out) throw std::runtime_error("writing the replay buffer failed");
}

void ReplayBuffer::load(std::istream& in) {
  nn::BinaryReader r(in, "replay");
  const std::int64_t obs = r.i64("obs_dim"), act = r.i64("act_dim");
  if (obs != obs_dim_ || act != act_dim_)
    throw std::invalid_argument("replay buffer file has obs_dim " + std::to_string(obs) +
                                ", act_dim " + std::to_string(act) + "; expected " +
                                std::to_string(obs_dim_) + ", " + std::to_string(act_dim_));
  const std::int64_t stored_capacity = r.i64("capacity");
  const std::int64_t size = r.i64("size"), next = r.i64("next");
  if (size < 0 || size > stored_capacity || next < 0 ||
      next >= std::max<std::int64_t>(stored_capacity, 1))
    throw std::invalid_argument("replay buffer file: damaged size/position");
  if (size > static_cast<std::int64_t>(capacity_))
    throw std::invalid_argument("replay buffer file holds " + std::to_string(size) +
                                " transitions, more than this buffer's capacity " +
                                std::to_string(capacity_));
  // Read into the first `size` rows of scratch columns, then commit (nothing half-loaded).
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix o(size, obs_dim_), a(size, act_dim_), n(size, obs_dim_);
  Eigen::VectorXf rew(size), term(size);
  r.floats("obs", o.data(), size, obs_dim_);
  r.floats("actions", a.data(), size, act_dim_);
  r.floats("next_obs", n.data(), size, obs_dim_);
  r.floats("rewards", rew.data(), size, 1);
  r.floats("terminated", term.data(), size, 1);
  std::mt19937_64 rng;
  r.rng("rng", rng);
  obs_.topRows(size) = o;
  actions_.topRows(size) = a;
  next_obs_.topRows(size) = n;
  rewards_.head(size) = rew;
  terminated_.head(size) = term;
  size_ = static_cast<std::size_t>(size);
  // Same capacity: continue the ring where it was. Another capacity (transfer): append
  // after the loaded transitions.
  next_ = stored_capacity == static_cast<std::int64_t>(capacity_) ? static_cast<std::size_t>(next)
                                                                  : size_ % capacity_;
  rng_ = rng;
}

}  // namespace fragaria::rl::agents
