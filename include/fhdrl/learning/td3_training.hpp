#pragma once
/// TD3 training and evaluation of the navigation policy on NavEnv, as `fhdrl_train` runs them: the
/// config and its YAML file, the trainer, and the evaluation.
#include <fhdrl/learning/evaluation.hpp>
#include <fhdrl/learning/td3_trainer.hpp>
#include <fhdrl/learning/td3_training_config.hpp>
