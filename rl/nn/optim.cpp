// Adam (PyTorch semantics) and target-network averaging.
#include "rl/nn/optim.h"

#include "rl/nn/serialize.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fragaria::rl::nn {

Adam::Adam(double learning_rate, double beta1, double beta2, double eps)
    : learning_rate_(learning_rate), beta1_(beta1), beta2_(beta2), eps_(eps) {}

void Adam::bind(const std::vector<ParamView>& params) {
  std::vector<State> state(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    bool kept = false;
    for (std::size_t j = 0; j < params_.size(); ++j) {
      if (params_[j].value == params[i].value && state_[j].m.rows() == params[i].value->rows() &&
          state_[j].m.cols() == params[i].value->cols()) {
        state[i] = std::move(state_[j]);
        kept = true;
        break;
      }
    }
    if (!kept) {
      state[i].m.setZero(params[i].value->rows(), params[i].value->cols());
      state[i].v.setZero(params[i].value->rows(), params[i].value->cols());
      state[i].step = 0;
    }
  }
  params_ = params;
  state_ = std::move(state);
}

void Adam::step() {
  step(0, params_.size());
}

namespace {
// The elements step() takes at a time: the parameter, its gradient and both moments of a
// chunk stay in the L1 cache across the three vectorised statements.
constexpr Eigen::Index kChunk = 1024;
}  // namespace

void Adam::step(std::size_t first, std::size_t last) {
  for (std::size_t i = first; i < last; ++i) {
    ++state_[i].step;
    const Factors f = factors(i);
    const Eigen::Index size = params_[i].grad->size();
    for (Eigen::Index at = 0; at < size; at += kChunk)
      step_chunk(i, at, std::min(kChunk, size - at), f);
  }
}

void Adam::begin_step() {
  for (State& s : state_) ++s.step;
}

void Adam::step_part(int part, int parts, const std::vector<std::vector<Matrix*>>& added) {
  for (const auto& slot : added) {
    if (slot.size() != params_.size())
      throw std::invalid_argument("Adam::step_part: " + std::to_string(slot.size()) +
                                  " added gradients for " + std::to_string(params_.size()) +
                                  " parameters");
    for (std::size_t i = 0; i < slot.size(); ++i)
      if (slot[i] != nullptr && (slot[i]->rows() != params_[i].grad->rows() ||
                                 slot[i]->cols() != params_[i].grad->cols()))
        throw std::invalid_argument("Adam::step_part: the added gradient of '" + params_[i].name +
                                    "' has another shape than the parameter's");
  }
  Eigen::Index total = 0;
  for (const ParamView& p : params_) total += p.grad->size();
  // Chunk by chunk in order; a chunk is this part's when its first element's place in the
  // whole falls in the part's share [part total / parts, (part + 1) total / parts).
  const Eigen::Index begin = total * part / parts, end = total * (part + 1) / parts;
  Eigen::Index offset = 0;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    Matrix& g = *params_[i].grad;
    const Eigen::Index size = g.size();
    const bool mine = offset < end && offset + size > begin;
    const Factors f = mine ? factors(i) : Factors{};
    for (Eigen::Index at = 0; mine && at < size; at += kChunk) {
      if (offset + at < begin || offset + at >= end) continue;
      const Eigen::Index n = std::min(kChunk, size - at);
      for (const auto& slot : added)
        if (slot[i] != nullptr)
          Eigen::Map<Eigen::ArrayXf>(g.data() + at, n) +=
              Eigen::Map<const Eigen::ArrayXf>(slot[i]->data() + at, n);
      step_chunk(i, at, n, f);
    }
    offset += size;
  }
}

Adam::Factors Adam::factors(std::size_t i) const {
  // PyTorch computes the bias corrections in double and the update in the tensor's type.
  const double step = static_cast<double>(state_[i].step);
  const double bias_correction1 = 1.0 - std::pow(beta1_, step);
  const double bias_correction2 = 1.0 - std::pow(beta2_, step);
  return {static_cast<float>(beta1_), static_cast<float>(beta2_),
          static_cast<float>(learning_rate_ / bias_correction1),
          static_cast<float>(1.0 / std::sqrt(bias_correction2)), static_cast<float>(eps_)};
}

void Adam::step_chunk(std::size_t i, Eigen::Index at, Eigen::Index n, const Factors& f) {
  State& s = state_[i];
  const float b1 = f.beta1, b2 = f.beta2;
  auto gc = Eigen::Map<const Eigen::ArrayXf>(params_[i].grad->data() + at, n);
  auto mc = Eigen::Map<Eigen::ArrayXf>(s.m.data() + at, n);
  auto vc = Eigen::Map<Eigen::ArrayXf>(s.v.data() + at, n);
  auto pc = Eigen::Map<Eigen::ArrayXf>(params_[i].value->data() + at, n);
  mc = b1 * mc + (1.0f - b1) * gc;
  vc = b2 * vc + (1.0f - b2) * gc.square();
  pc -= f.step_size * mc / (vc.sqrt() * f.inv_sqrt_bc2 + f.eps);
}

void Adam::save(BinaryWriter& out, const std::string& prefix) const {
  out.f64(prefix + "learning_rate", learning_rate_);
  out.i64(prefix + "count", static_cast<std::int64_t>(params_.size()));
  for (std::size_t i = 0; i < params_.size(); ++i) {
    out.matrix(prefix + params_[i].name + ".exp_avg", state_[i].m);
    out.matrix(prefix + params_[i].name + ".exp_avg_sq", state_[i].v);
    out.i64(prefix + params_[i].name + ".step", state_[i].step);
  }
}

void Adam::load(BinaryReader& in, const std::string& prefix) {
  learning_rate_ = in.f64(prefix + "learning_rate");
  const std::int64_t count = in.i64(prefix + "count");
  if (count != static_cast<std::int64_t>(params_.size()))
    throw std::invalid_argument("optimiser " + prefix + ": " + std::to_string(count) +
                                " parameters stored, expected " + std::to_string(params_.size()));
  for (std::size_t i = 0; i < params_.size(); ++i) {
    in.matrix(prefix + params_[i].name + ".exp_avg", state_[i].m);
    in.matrix(prefix + params_[i].name + ".exp_avg_sq", state_[i].v);
    state_[i].step = in.i64(prefix + params_[i].name + ".step");
  }
}

void polyak_update(std::span<const ParamView> source, std::span<const ParamView> target,
                   double tau) {
  const float t = static_cast<float>(tau), keep = static_cast<float>(1.0 - tau);
  for (std::size_t i = 0; i < source.size(); ++i)
    target[i].value->array() = keep * target[i].value->array() + t * source[i].value->array();
}

void copy_parameters(const std::vector<ParamView>& source, const std::vector<ParamView>& target) {
  for (std::size_t i = 0; i < source.size(); ++i) *target[i].value = *source[i].value;
}

bool all_finite(const std::vector<ParamView>& params) {
  for (const auto& p : params)
    if (!p.value->allFinite()) return false;
  return true;
}

}  // namespace fragaria::rl::nn
