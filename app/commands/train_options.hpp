#pragma once
// The `train` options (train::train_options(), docs/cli.md), shared by train, demo, view and screenshot.
#include <initializer_list>
#include <string>
#include <string_view>

#include "app/args.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::app {

// Reads the train options over `defaults`; flags in `skip` belong to the calling command (view's
// --backend is its GL context) and are left to it.
train::TrainConfig parse_train_options(Args& a, train::TrainConfig defaults = {},
                                       std::initializer_list<std::string_view> skip = {});
// One line per option, defaults printed from `defaults`.
std::string train_options_help(const train::TrainConfig& defaults = {});
// Runs a configured training with a progress bar; throws prism3d::Error on failure.
int run_training(const train::TrainConfig& cfg, bool quiet);

}  // namespace prism3d::app
