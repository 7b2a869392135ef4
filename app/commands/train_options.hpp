#pragma once
// The `train` options (CLI.md), shared by `train` and `demo`.
#include <string>

#include "app/args.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::app {

train::TrainConfig parse_train_options(Args& a, train::TrainConfig defaults = {});
std::string train_options_help();
// Runs a configured training with a progress bar; throws prism3d::Error on failure.
int run_training(const train::TrainConfig& cfg, bool quiet);

}  // namespace prism3d::app
