// fhdrl_train: trains the TD3 navigation policy on NavEnv, or evaluates a trained actor.
#include "app_common.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/td3_training.hpp>

#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

namespace {

const char* const kFooter =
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
    "  fhdrl_train --eval --episodes 30     the shipped actor (weights/td3_actor.safetensors)\n";

std::string joined(int argc, char** argv) {
  std::ostringstream command;
  for (int i = 0; i < argc; ++i) command << (i ? " " : "") << argv[i];
  return command.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train the FH-DRL TD3 local-navigation policy in the simulator, or evaluate a trained actor",
               "fhdrl_train"};
  app.footer(std::string(kFooter) + fhdrl::app::exit_codes_help());
  std::string config_path, out_path, resume_dir, eval_path, baseline;
  fhdrl::Td3TrainingOverrides overrides;
  std::uint64_t seed = 0;
  int episodes = 200;
  bool no_shield = false;
  app.add_option("--config", config_path, "training YAML (configs/td3.yaml)")->check(CLI::ExistingFile);
  app.add_option("--steps", overrides.total_steps, "environment steps (overrides training.total_steps)");
  auto* seed_opt = fhdrl::app::add_seed_option(app, "--seed", seed, "seed of the run, or of the evaluation episodes");
  app.add_option("--out", out_path, "where the trained actor goes (weights/NAME.safetensors)");
  app.add_option("--resume", resume_dir, "checkpoint dir to continue training from");
  auto* eval_opt =
      app.add_option("--eval", eval_path, "evaluate this actor (none given: the shipped one) instead of training")
          ->expected(0, 1)
          ->check(CLI::ExistingFile);
  app.add_option("--episodes", episodes, "evaluation episodes")->check(CLI::PositiveNumber);
  app.add_option("--eval-baseline", baseline,
                 "evaluate a fixed policy instead of an actor: 'stop' (stand still for the whole episode: how often "
                 "the moving obstacles hit a robot that does nothing)")
      ->check(CLI::IsMember({"stop"}));
  app.add_flag("--no-shield", no_shield, "evaluate the bare actor, without the dynamic-obstacle shield");
  app.add_option("--dynamic-obstacles", overrides.dynamic_obstacles, "dynamic obstacle count (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lidar-noise", overrides.lidar_noise,
                 "metres of Gaussian noise on every lidar return (overrides lidar.noise_stddev)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--lidar-dropout", overrides.lidar_dropout,
                 "probability that a lidar beam gives no reading, NaN (overrides lidar.dropout)")
      ->check(CLI::Range(0.0, 1.0));

  return fhdrl::app::run(app, argc, argv, [&] {
    if (eval_opt->count() && eval_path.empty()) eval_path = fhdrl::app::shipped_weights();
    fhdrl::Td3TrainingConfig config = fhdrl::td3_training_config(config_path, overrides);
    const std::uint64_t eval_seed = seed_opt->count() ? seed : config.seed;
    if (!baseline.empty()) {
      if (!eval_path.empty()) throw fhdrl::ParameterError("--eval-baseline", "evaluates instead of --eval; give one");
      std::cout << fhdrl::evaluate_stop_baseline(config, episodes, eval_seed) << std::endl;
      return 0;
    }
    if (!eval_path.empty()) {
      std::cout << fhdrl::evaluate_weights_file(config, eval_path, episodes, eval_seed, !no_shield) << std::endl;
      return 0;
    }
    if (out_path.empty()) throw fhdrl::ParameterError("--out", "required when training (or pass --eval W)");
    if (seed_opt->count()) config.seed = seed;
    const fhdrl::TrainingOutputs outputs{out_path, resume_dir, joined(argc, argv), nullptr};
    std::cout << fhdrl::train_td3(config, outputs, std::cout).to_json() << std::endl;
    return 0;
  });
}
