#pragma once
// The command-line flags of sfm::InitOptions, declared once (flag, help, field, parser; defaults
// printed from the struct) for every command that initialises: init, bench init, bench tracks,
// and the trainer's builtin/colmap init (train, view, demo).
#include <string>

#include "app/args.hpp"
#include "core/sfm/init_options.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::app {

// Reads every init flag present into `options` (the method, --model and --out are the
// commands' own), then checks them: a value out of range is a UsageError naming its flag.
void add_init_options(Args& a, sfm::InitOptions& options);
// Their help lines, with the defaults of a default sfm::InitOptions; without --threads where the
// command lists it already (train, view, demo: it sets the SfM's threads too).
std::string init_options_help(bool with_threads = true);

// --edi-method exact|binned, --edi-bins N, --edi-c auto|scene|VALUE into options.events.edi.
void add_edi_options(Args& a, sfm::InitOptions& options);
std::string edi_options_help();

// For the trainer's initialisation: add_init_options and add_edi_options into config.sfm, the
// SfM's threads from --threads when given, and its progress lines off with quiet.
void add_training_init_options(Args& a, train::TrainConfig& config, bool quiet);

}  // namespace prism3d::app
