#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/safetensors.hpp>
#include <fhdrl/learning/td3.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

namespace fhdrl {
namespace {

using json = nlohmann::json;
constexpr const char* kCheckpointJson = "td3_checkpoint.json";
constexpr int kCheckpointVersion = 1;

std::vector<int> sizes_with(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> sizes{in};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(out);
  return sizes;
}

std::vector<Activation> relu_then(std::size_t hidden_layers, Activation last) {
  std::vector<Activation> acts(hidden_layers, Activation::relu());
  acts.push_back(last);
  return acts;
}

Mlp make_actor(const Td3Config& c, Rng& rng) {
  return Mlp(sizes_with(c.obs_dim, c.actor_hidden, c.act_dim), relu_then(c.actor_hidden.size(), Activation::tanh()), rng);
}

Mlp make_critic(const Td3Config& c, Rng& rng) {
  return Mlp(sizes_with(c.obs_dim + c.act_dim, c.critic_hidden, 1),
             relu_then(c.critic_hidden.size(), Activation::identity()), rng);
}

const Td3Config& validated(const Td3Config& c) {
  c.validate();
  return c;
}

Tensor matrix_tensor(const Eigen::MatrixXf& m) {
  Tensor t;
  t.shape = {m.rows(), m.cols()};
  t.values.resize(static_cast<std::size_t>(m.size()));
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(t.values.data(), m.rows(),
                                                                                      m.cols()) = m;
  return t;
}

Tensor vector_tensor(const float* data, std::int64_t rows, std::int64_t cols) {
  Tensor t;
  t.shape = {rows, cols};
  t.values.assign(data, data + rows * cols);
  return t;
}

const Tensor& find_tensor(const std::string& path, const SafeTensors& file, const std::string& name,
                          const std::vector<std::int64_t>& shape) {
  const auto it = file.tensors.find(name);
  if (it == file.tensors.end()) throw FormatError(path, "missing tensor '" + name + "'");
  if (it->second.shape != shape) throw FormatError(path, "tensor '" + name + "' has the wrong shape");
  return it->second;
}

void save_adam(const Adam& adam, const std::string& path) {
  SafeTensors file;
  file.metadata["fhdrl.adam_step"] = std::to_string(adam.step_count());
  for (std::size_t l = 0; l < adam.weight_m().size(); ++l) {
    const std::string p = "layers." + std::to_string(l);
    file.tensors[p + ".weight.m"] = matrix_tensor(adam.weight_m()[l]);
    file.tensors[p + ".weight.v"] = matrix_tensor(adam.weight_v()[l]);
    file.tensors[p + ".bias.m"] = vector_tensor(adam.bias_m()[l].data(), adam.bias_m()[l].size(), 1);
    file.tensors[p + ".bias.v"] = vector_tensor(adam.bias_v()[l].data(), adam.bias_v()[l].size(), 1);
  }
  write_safetensors(path, file);
}

void load_adam(Adam& adam, const std::string& path) {
  const SafeTensors file = read_safetensors(path);
  const auto step = file.metadata.find("fhdrl.adam_step");
  if (step == file.metadata.end()) throw FormatError(path, "missing metadata 'fhdrl.adam_step'");
  try {
    adam.set_step_count(std::stoll(step->second));
  } catch (const std::exception&) {
    throw FormatError(path, "metadata 'fhdrl.adam_step' = '" + step->second + "' is not an integer");
  }
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (std::size_t l = 0; l < adam.weight_m().size(); ++l) {
    const std::string p = "layers." + std::to_string(l);
    auto load_matrix = [&](Eigen::MatrixXf& m, const std::string& name) {
      const Tensor& t = find_tensor(path, file, name, {m.rows(), m.cols()});
      m = Eigen::Map<const RowMajor>(t.values.data(), m.rows(), m.cols());
    };
    auto load_vector = [&](Eigen::VectorXf& v, const std::string& name) {
      const Tensor& t = find_tensor(path, file, name, {v.size(), 1});
      v = Eigen::Map<const Eigen::VectorXf>(t.values.data(), v.size());
    };
    load_matrix(adam.weight_m()[l], p + ".weight.m");
    load_matrix(adam.weight_v()[l], p + ".weight.v");
    load_vector(adam.bias_m()[l], p + ".bias.m");
    load_vector(adam.bias_v()[l], p + ".bias.v");
  }
}

void load_network(Mlp& net, const std::string& path) {
  Mlp loaded = load_mlp(path);
  if (!loaded.same_shape(net)) throw FormatError(path, "network architecture differs from the Td3Config");
  net.copy_parameters_from(loaded);
}

}  // namespace

void Td3Config::validate() const {
  require(obs_dim > 0, "td3.obs_dim", "> 0", obs_dim);
  require(act_dim > 0, "td3.act_dim", "> 0", act_dim);
  for (std::size_t i = 0; i < actor_hidden.size(); ++i)
    require(actor_hidden[i] > 0, "td3.actor_hidden[" + std::to_string(i) + "]", "> 0", actor_hidden[i]);
  for (std::size_t i = 0; i < critic_hidden.size(); ++i)
    require(critic_hidden[i] > 0, "td3.critic_hidden[" + std::to_string(i) + "]", "> 0", critic_hidden[i]);
  require(std::isfinite(actor_lr) && actor_lr > 0.0f, "td3.actor_lr", "> 0", actor_lr);
  require(std::isfinite(critic_lr) && critic_lr > 0.0f, "td3.critic_lr", "> 0", critic_lr);
  require(gamma >= 0.0f && gamma <= 1.0f, "td3.gamma", "in [0, 1]", gamma);
  require(tau > 0.0f && tau <= 1.0f, "td3.tau", "in (0, 1]", tau);
  require(std::isfinite(policy_noise) && policy_noise >= 0.0f, "td3.policy_noise", ">= 0", policy_noise);
  require(std::isfinite(noise_clip) && noise_clip >= 0.0f, "td3.noise_clip", ">= 0", noise_clip);
  require(policy_delay >= 1, "td3.policy_delay", ">= 1", policy_delay);
  require(batch_size >= 1, "td3.batch_size", ">= 1", batch_size);
  require(buffer_capacity >= static_cast<std::size_t>(batch_size), "td3.buffer_capacity", ">= batch_size",
          static_cast<double>(buffer_capacity));
}

Td3::Td3(const Td3Config& config, Rng& init_rng)
    : config_(validated(config)),
      actor_(make_actor(config_, init_rng)),
      actor_target_(actor_),
      critic1_(make_critic(config_, init_rng)),
      critic2_(make_critic(config_, init_rng)),
      critic1_target_(critic1_),
      critic2_target_(critic2_),
      actor_opt_(actor_, AdamConfig{config_.actor_lr}),
      critic1_opt_(critic1_, AdamConfig{config_.critic_lr}),
      critic2_opt_(critic2_, AdamConfig{config_.critic_lr}),
      buffer_(config_.buffer_capacity, config_.obs_dim, config_.act_dim) {}

void Td3::act(const float* obs, float* action) { actor_.forward(obs, action); }

void Td3::add_transition(const float* obs, const float* action, float reward, const float* next_obs, bool done) {
  buffer_.add(obs, action, reward, next_obs, done);
}

void Td3::compute_critic_target(const TransitionBatch& batch, Rng& rng, Eigen::RowVectorXf& y) {
  const Eigen::Index n = batch.next_obs.cols();
  next_action_ = actor_target_.forward(batch.next_obs);
  const double clip = config_.noise_clip;
  for (Eigen::Index i = 0; i < next_action_.size(); ++i) {
    const double noise = std::clamp(config_.policy_noise * rng.normal(), -clip, clip);
    next_action_.data()[i] = static_cast<float>(std::clamp(next_action_.data()[i] + noise, -1.0, 1.0));
  }
  critic_input_.resize(config_.obs_dim + config_.act_dim, n);
  critic_input_.topRows(config_.obs_dim) = batch.next_obs;
  critic_input_.bottomRows(config_.act_dim) = next_action_;
  q_min_ = critic1_target_.forward(critic_input_);
  q_min_ = q_min_.cwiseMin(critic2_target_.forward(critic_input_));
  y = batch.reward.array() + config_.gamma * (1.0f - batch.done.array()) * q_min_.array();
}

float Td3::train_critic(Mlp& critic, Adam& optimizer) {
  const auto& q = critic.forward(critic_input_);
  const float inv_n = 1.0f / static_cast<float>(q.cols());
  grad_q_ = q - target_;
  const float loss = grad_q_.squaredNorm() * inv_n;
  grad_q_ *= 2.0f * inv_n;  // d/dq of mean (q - y)^2
  critic.backward(grad_q_);
  optimizer.step(critic);
  return loss;
}

Td3Losses Td3::update(Rng& rng) {
  Td3Losses losses;
  if (buffer_.size() < static_cast<std::size_t>(config_.batch_size)) return losses;
  buffer_.sample(config_.batch_size, rng, batch_);
  compute_critic_target(batch_, rng, target_);

  critic_input_.topRows(config_.obs_dim) = batch_.obs;
  critic_input_.bottomRows(config_.act_dim) = batch_.action;
  losses.critic_loss = train_critic(critic1_, critic1_opt_) + train_critic(critic2_, critic2_opt_);
  losses.critic_updated = true;
  ++critic_updates_;

  if (critic_updates_ % config_.policy_delay == 0) {
    critic_input_.bottomRows(config_.act_dim) = actor_.forward(batch_.obs);
    const auto& q = critic1_.forward(critic_input_);
    losses.actor_loss = -q.mean();
    grad_q_.setConstant(1, q.cols(), -1.0f / static_cast<float>(q.cols()));
    // Only the input gradient of Q1 is wanted: Q1's parameter gradients are not computed.
    critic1_.backward_input_only(grad_q_, grad_critic_input_);
    actor_.backward(grad_critic_input_.bottomRows(config_.act_dim));
    actor_opt_.step(actor_);
    actor_target_.polyak_update(actor_, config_.tau);
    critic1_target_.polyak_update(critic1_, config_.tau);
    critic2_target_.polyak_update(critic2_, config_.tau);
    losses.actor_updated = true;
    ++actor_updates_;
  }
  return losses;
}

void Td3::save_checkpoint(const std::string& dir, const std::function<void(const std::string&)>& after_file) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError(dir, "cannot create checkpoint directory: " + ec.message());
  const std::filesystem::path root(dir);
  auto written = [&](const std::string& name) {
    if (after_file) after_file((root / name).string());
  };
  const std::pair<const Mlp*, const char*> networks[] = {
      {&actor_, "actor.safetensors"},         {&actor_target_, "actor_target.safetensors"},
      {&critic1_, "critic1.safetensors"},     {&critic2_, "critic2.safetensors"},
      {&critic1_target_, "critic1_target.safetensors"}, {&critic2_target_, "critic2_target.safetensors"}};
  for (const auto& [net, name] : networks) {
    save_mlp(*net, (root / name).string());
    written(name);
  }
  const std::pair<const Adam*, const char*> optimizers[] = {{&actor_opt_, "actor_adam.safetensors"},
                                                            {&critic1_opt_, "critic1_adam.safetensors"},
                                                            {&critic2_opt_, "critic2_adam.safetensors"}};
  for (const auto& [adam, name] : optimizers) {
    save_adam(*adam, (root / name).string());
    written(name);
  }

  SafeTensors replay;
  const auto n = static_cast<std::int64_t>(buffer_.size());
  const std::int64_t o = config_.obs_dim, a = config_.act_dim;
  replay.tensors["obs"] = vector_tensor(buffer_.obs_data().data(), n, o);
  replay.tensors["next_obs"] = vector_tensor(buffer_.next_obs_data().data(), n, o);
  replay.tensors["action"] = vector_tensor(buffer_.action_data().data(), n, a);
  replay.tensors["reward"] = vector_tensor(buffer_.reward_data().data(), n, 1);
  replay.tensors["done"] = vector_tensor(buffer_.done_data().data(), n, 1);
  write_safetensors((root / "replay_buffer.safetensors").string(), replay);
  written("replay_buffer.safetensors");

  const json state = {
      {"version", kCheckpointVersion},
      {"obs_dim", config_.obs_dim},
      {"act_dim", config_.act_dim},
      {"actor_hidden", config_.actor_hidden},
      {"critic_hidden", config_.critic_hidden},
      {"buffer_capacity", config_.buffer_capacity},
      {"buffer_size", buffer_.size()},
      {"buffer_next_slot", buffer_.next_slot()},
      {"critic_updates", critic_updates_},
      {"actor_updates", actor_updates_},
      {"hyperparameters",
       {{"actor_lr", config_.actor_lr}, {"critic_lr", config_.critic_lr}, {"gamma", config_.gamma},
        {"tau", config_.tau}, {"policy_noise", config_.policy_noise}, {"noise_clip", config_.noise_clip},
        {"policy_delay", config_.policy_delay}, {"batch_size", config_.batch_size}}}};
  // The JSON is written last: a checkpoint without it is incomplete and load refuses it.
  write_file_atomically((root / kCheckpointJson).string(), state.dump(2) + "\n");
  written(kCheckpointJson);
}

void Td3::load_checkpoint(const std::string& dir) {
  const std::filesystem::path root(dir);
  const std::string json_path = (root / kCheckpointJson).string();
  std::ifstream in(json_path);
  if (!in) throw FileError(json_path, "cannot open checkpoint state");
  json state;
  std::size_t buffer_size = 0, next_slot = 0;
  std::int64_t critic_updates = 0, actor_updates = 0;
  try {
    state = json::parse(in);
    if (state.at("version").get<int>() != kCheckpointVersion) throw FormatError(json_path, "unsupported version");
    if (state.at("obs_dim").get<int>() != config_.obs_dim || state.at("act_dim").get<int>() != config_.act_dim ||
        state.at("actor_hidden").get<std::vector<int>>() != config_.actor_hidden ||
        state.at("critic_hidden").get<std::vector<int>>() != config_.critic_hidden) {
      throw FormatError(json_path, "network architecture differs from this Td3Config");
    }
    if (state.at("buffer_capacity").get<std::size_t>() != config_.buffer_capacity)
      throw FormatError(json_path, "buffer_capacity differs from this Td3Config");
    buffer_size = state.at("buffer_size").get<std::size_t>();
    next_slot = state.at("buffer_next_slot").get<std::size_t>();
    critic_updates = state.at("critic_updates").get<std::int64_t>();
    actor_updates = state.at("actor_updates").get<std::int64_t>();
  } catch (const json::exception& e) {
    throw FormatError(json_path, std::string("bad checkpoint state: ") + e.what());
  }
  if (buffer_size > config_.buffer_capacity || next_slot >= config_.buffer_capacity)
    throw FormatError(json_path, "buffer position out of range");

  load_network(actor_, (root / "actor.safetensors").string());
  load_network(actor_target_, (root / "actor_target.safetensors").string());
  load_network(critic1_, (root / "critic1.safetensors").string());
  load_network(critic2_, (root / "critic2.safetensors").string());
  load_network(critic1_target_, (root / "critic1_target.safetensors").string());
  load_network(critic2_target_, (root / "critic2_target.safetensors").string());
  load_adam(actor_opt_, (root / "actor_adam.safetensors").string());
  load_adam(critic1_opt_, (root / "critic1_adam.safetensors").string());
  load_adam(critic2_opt_, (root / "critic2_adam.safetensors").string());

  const std::string replay_path = (root / "replay_buffer.safetensors").string();
  const SafeTensors replay = read_safetensors(replay_path);
  const auto n = static_cast<std::int64_t>(buffer_size);
  const std::int64_t o = config_.obs_dim, a = config_.act_dim;
  auto restore = [&](const char* name, std::int64_t width, std::vector<float>& dst) {
    const Tensor& t = find_tensor(replay_path, replay, name, {n, width});
    std::copy(t.values.begin(), t.values.end(), dst.begin());
  };
  restore("obs", o, buffer_.obs_data());
  restore("next_obs", o, buffer_.next_obs_data());
  restore("action", a, buffer_.action_data());
  restore("reward", 1, buffer_.reward_data());
  restore("done", 1, buffer_.done_data());
  buffer_.set_position(buffer_size, next_slot);
  critic_updates_ = critic_updates;
  actor_updates_ = actor_updates;
}

}  // namespace fhdrl
