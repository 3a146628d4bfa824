// fhdrl_train: trains the TD3 navigation policy on NavEnv, or evaluates a trained actor.
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/td3_training.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>

int main(int argc, char** argv) {
  CLI::App app{"Train the FH-DRL TD3 local-navigation policy in the simulator, or evaluate a trained actor"};
  app.footer(
      "Examples:\n"
      "  fhdrl_train --config configs/td3.yaml --seed 1 --out out/td3/td3_actor.safetensors\n"
      "      progress every training.log_every steps; beside --out: <stem>_episodes.csv, _losses.csv,\n"
      "      _eval.csv, _best.safetensors (best in-training evaluation) and _checkpoint/ (for --resume)\n"
      "  fhdrl_train --eval weights/td3_actor.safetensors --episodes 200 --dynamic-obstacles 6\n"
      "      one JSON line: success/collision/timeout rates with 95 % intervals, on evaluation episodes\n"
      "      never used in training (--seed picks the stream; the observation layout comes from the file),\n"
      "      of the actor as fhdrl_explore's TD3 controller runs it: behind the lidar dynamic-obstacle\n"
      "      shield (td3_controller defaults); \"actor_only\" holds the same episodes without it\n"
      "  fhdrl_train --eval W --no-shield      the bare actor only\n"
      "  fhdrl_train --eval W --lidar-noise 0.01 --lidar-dropout 0.05   the same with a noisier lidar\n"
      "  fhdrl_train --eval-baseline stop --dynamic-obstacles 6     how often a robot that stays put is hit\n"
      "Bad input (missing or corrupt files, out-of-range options) exits non-zero with a message naming it.");
  std::string config_path, out_path, resume_dir, eval_path;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  int episodes = 200;
  int dynamic_obstacles = -1;
  std::string baseline;
  bool no_shield = false;
  double lidar_noise = -1.0, lidar_dropout = -1.0;
  app.add_option("--config", config_path, "training YAML (configs/td3.yaml)")->check(CLI::ExistingFile);
  app.add_option("--steps", steps, "environment steps (overrides training.total_steps)");
  auto* seed_opt = app.add_option("--seed", seed, "seed of the run, or of the evaluation episodes");
  app.add_option("--out", out_path, "where the trained actor goes (weights/NAME.safetensors)");
  app.add_option("--resume", resume_dir, "checkpoint dir to continue training from")->check(CLI::ExistingDirectory);
  app.add_option("--eval", eval_path, "evaluate this actor instead of training")->check(CLI::ExistingFile);
  app.add_option("--episodes", episodes, "evaluation episodes")->check(CLI::PositiveNumber);
  app.add_option("--eval-baseline", baseline,
                 "evaluate a fixed policy instead of an actor: 'stop' (stand still for the whole episode: how often "
                 "the moving obstacles hit a robot that does nothing)")
      ->check(CLI::IsMember({"stop"}));
  app.add_flag("--no-shield", no_shield, "evaluate the bare actor, without the dynamic-obstacle shield");
  app.add_option("--dynamic-obstacles", dynamic_obstacles, "dynamic obstacle count (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lidar-noise", lidar_noise, "metres of Gaussian noise on every lidar return (overrides sim.lidar)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--lidar-dropout", lidar_dropout, "probability that a lidar beam reads no return (overrides sim.lidar)")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);

  try {
    fhdrl::Td3TrainingConfig config;
    if (!config_path.empty()) config = fhdrl::load_td3_training_config(config_path);
    if (steps > 0) config.total_steps = steps;
    if (dynamic_obstacles >= 0) config.env.sim.obstacles.count = dynamic_obstacles;
    if (lidar_noise >= 0.0) config.env.sim.lidar.noise_stddev = lidar_noise;
    if (lidar_dropout >= 0.0) config.env.sim.lidar.dropout = lidar_dropout;

    if (!baseline.empty()) {
      if (!eval_path.empty()) throw fhdrl::ParameterError("--eval-baseline", "evaluates instead of --eval; give one");
      config.env.maps.clear();
      for (const auto& p : config.map_paths) config.env.maps.push_back(fhdrl::load_map(p).grid);
      config.env.observation.max_reverse_v = 0.0;  // a0 = -1 is a stop
      fhdrl::NavEnv env(config.env);
      fhdrl::Mlp stop({env.obs_dim(), 2}, {fhdrl::Activation::tanh()});  // zero weights
      stop.layer(0).bias(0) = -20.0f;                                   // a0 = tanh(-20) = -1: v = 0
      const std::uint64_t eval_seed = seed_opt->count() ? seed : config.seed;
      std::cout << fhdrl::evaluate_actor(stop, env, episodes, eval_seed).to_json() << std::endl;
      return 0;
    }
    if (!eval_path.empty()) {
      fhdrl::LoadedMlp loaded = fhdrl::load_mlp_with_metadata(eval_path);
      // Observe as the actor was trained to (its metadata), whatever the config says.
      config.env.observation = fhdrl::observation_config_from_metadata(loaded.metadata, eval_path);
      fhdrl::PolicyObservation(config.env.observation).check_metadata(loaded.metadata, eval_path);
      config.env.maps.clear();
      for (const auto& p : config.map_paths) config.env.maps.push_back(fhdrl::load_map(p).grid);
      fhdrl::NavEnv env(config.env);
      const std::uint64_t eval_seed = seed_opt->count() ? seed : config.seed;
      const fhdrl::EvalResult bare = fhdrl::evaluate_actor(loaded.mlp, env, episodes, eval_seed);
      if (no_shield) {
        std::cout << bare.to_json() << std::endl;
        return 0;
      }
      fhdrl::DynamicShield shield(fhdrl::Td3ControllerConfig{}.dynamic_shield,
                                  fhdrl::command_limits(config.env.observation));
      const fhdrl::EvalResult shielded = fhdrl::evaluate_actor(loaded.mlp, env, episodes, eval_seed, &shield);
      nlohmann::json j = nlohmann::json::parse(shielded.to_json());
      j["actor_only"] = nlohmann::json::parse(bare.to_json());
      std::cout << j.dump() << std::endl;
      return 0;
    }
    if (out_path.empty()) throw fhdrl::ParameterError("--out", "required when training (or pass --eval W)");
    if (seed_opt->count()) config.seed = seed;
    std::ostringstream command;
    for (int i = 0; i < argc; ++i) command << (i ? " " : "") << argv[i];
    fhdrl::TrainingOutputs outputs{out_path, resume_dir, command.str()};
    const fhdrl::EvalResult r = fhdrl::train_td3(config, outputs, std::cout);
    std::cout << r.to_json() << std::endl;
    return 0;
  } catch (const fhdrl::Error& e) {
    std::cerr << "fhdrl_train: " << e.what() << "\n";
    return 2;
  }
}
